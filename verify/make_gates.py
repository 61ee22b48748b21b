# Writes verify/gates.toml from the output of `rcbench verify --all` (id value lines).
# Usage: build/bin/rcbench verify --all > all.txt && python3 verify/make_gates.py all.txt
import re,sys,math
vals={}
for line in open(sys.argv[1]):
    m=re.match(r'^(\S+)\s+(\S+)\s',line)
    if not m: continue
    try: vals[m.group(1)]=float(m.group(2))
    except: pass
out=['# Committed gates for `rcbench verify --all` (docs/verification.md). Inclusive bounds.',
'# Stability gates are the theorems\' bounds; error gates are regression bounds: the value',
'# measured when the gate was written plus a 20 % margin (deterministic, seeded runs), so a',
'# change that makes tracking worse fails CI. Claims that hold are gated as holding; claims',
'# that do not hold are gated on their measured value (see docs/verification.md).','']
def g(id,mn=None,mx=None,reason=''):
    if id not in vals: print('MISSING',id,file=sys.stderr); return
    out.append('[[gate]]'); out.append('id = "%s"'%id)
    if mn is not None: out.append('min = %.6g'%mn)
    if mx is not None: out.append('max = %.6g'%mx)
    out.append('reason = "%s (measured %.6g)"'%(reason,vals[id])); out.append('')
# Variants, stages and references as the results set runs them (OwnPreset and
# PaperReferences in variants/presets.cc): tracking ids are stage/variant/reference/case/
# metric, at each variant's own stage only; stability ids are stage/variant/metric, on
# every stage. Orders are those of the output.
own={}; refs={}; plants=[]
for id in vals:
    parts=id.split('/')
    if parts[0]=='claim': continue
    if len(parts)==3 and parts[2]=='unstable_poles' and parts[0] not in plants: plants.append(parts[0])
    if len(parts)==5 and parts[4]=='e_rms_pct':
        own.setdefault(parts[1],parts[0])
        if parts[2] not in refs.setdefault(parts[0],[]): refs[parts[0]].append(parts[2])
plants=list(dict.fromkeys(own.values()))+[p for p in plants if p not in own.values()]  # own stages first
for v,p in own.items():
  for plant in plants:
    b='%s/%s/'%(plant,v); tag='own preset' if plant==p else 'design of %s on the other stage'%p
    g(b+'unstable_poles',mx=0,reason='argument principle: no closed-loop pole outside the unit circle, '+tag)
    if vals.get(b+'hidden_marginal_poles',0)>0:  # parallel-rc: C and H both integrate (loop.h)
        g(b+'stable',mn=1,reason='input-output stable (argument principle): no pole outside the unit circle and no marginal pole but the hidden one at z = 1, '+tag)
        g(b+'hidden_marginal_poles',mx=1,reason='exactly the structurally uncontrollable mode of two parallel integrators (loop.h)')
        g(b+'marginal_poles',mx=1,reason='the one uncontrollable pole at z = 1 of an integrating C in parallel with a unit-DC H (docs)')
    else:
        g(b+'stable',mn=1,reason='asymptotically stable (argument principle), '+tag)
    for k in ['small-gain','cond2']:
        if b+k in vals and vals[b+k]<1:
            g(b+k,mx=0.999999,reason='sufficient small-gain condition < 1, '+tag)
    # The small-gain verdicts hold only with these stable (stability.cc, SideConditions).
    side={'S-stable':'spectral radius < 1','closed-loop-stable':'spectral radius < 1',
          'G-stable':'plant pole radius < 1 (cond2 needs G stable)',
          'P2-stable':'P2 pole radius < 1 (the small-gain factor needs it stable)',
          '1-W-stable':'W pole radius < 1','H-stable':'H pole radius < 1',
          'H-blocks-stable':'H1, H2, H3 pole radius < 1'}
    for k,why in side.items():
        if b+k in vals and vals[b+k]<1:
            g(b+k,mx=0.999999,reason=why+', '+tag)
  for r in refs[p]:
    for c in ['ideal','sensor']:
      b='%s/%s/%s/%s/'%(p,v,r,c)
      g(b+'e_rms_pct',mx=vals.get(b+'e_rms_pct',0)*1.2,reason='regression: measured +20 %')
      g(b+'e_max_pct',mx=vals.get(b+'e_max_pct',0)*1.2,reason='regression: measured +20 %')
      if c=='sensor': g(b+'e_rms_over_floor',mn=1,reason='the floor is a lower bound (Bode + Jensen)')
for id,v in vals.items():
  if id.startswith('claim/') and id.endswith('/holds'):
    base=id[:-6]
    if v==1: g(id,mn=1,reason='claim holds')
    else: g(base,mx=abs(vals[base])*1.2 if vals[base]>0 else 1e-9,reason='claim does not hold; regression on the measured value')
open('verify/gates.toml','w').write('\n'.join(out))
print(sum(1 for l in out if l=='[[gate]]'),'gates')
