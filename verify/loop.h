// The closed loop of a design and a plant as one interconnection of causal SISO blocks:
// block 0 is the plant G, the others realise the structure equation (variants/controller.h)
// with every lead moved into a delay so each block is causal. Input of block i:
//   v_i = sum_j m(i, j) y_j + ext(i) r.
// Stability tests (closed_loop.h, argument_principle.h) and the small-gain checks all
// work from this one description.
//   LoopModel loop = BuildLoop(design, PlantModel{.tf = g, .ss = ModalDiscrete(spec)});
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "core/state_space.h"
#include "core/transfer_function.h"
#include "plant/modal_plant.h"
#include "variants/controller.h"
#include "variants/structure.h"

namespace rcbench {

// A plant model: its transfer function (for frequency responses) and optionally an exact
// state space of the same system (used for the closed-loop state matrix; modal ZOH is
// better conditioned than a canonical realisation of the polynomial).
struct PlantModel {
  TransferFunction tf;
  std::optional<StateSpace> ss;
};
// The checks evaluate a stage through tf, its z^-1 polynomial form, which must match the
// exact state space within this relative error (presets: 5.3e-8 at 10 kHz; paper 000's
// eight-pole stage reads 2.1e-5 at 100 kHz, where its poles crowd z = 1). 1e-6 keeps the
// checks' reported 4-6 significant digits.
inline constexpr double kPlantCoefficientRelTol = 1e-6;
// Throws std::invalid_argument when tf misses the state space by more than that.
PlantModel PlantModelFromSpec(const ModalSpec& spec);

// Relative tolerance on the design's and the plant's sample periods: any two printings of
// the same period to 10 or more significant digits agree within it; a real mismatch (1e-4
// against 5e-5 s) is a factor, not a rounding.
inline constexpr double kSamplePeriodRelTol = 1e-9;
// Throws std::invalid_argument, naming both periods, unless the design and the plant run at
// the same sample period: every check evaluates both at the same normalised frequency.
void RequireSameSamplePeriod(const ControllerDesign& d, double plant_sample_period_s);

struct LoopBlock {
  std::string name;
  TransferFunction tf;           // causal: delay >= 0
  std::optional<StateSpace> ss;  // realisation override (the plant)
};

struct LoopModel {
  std::string structure;
  std::vector<LoopBlock> blocks;  // blocks[0] = plant
  Eigen::MatrixXd m;              // k x k
  Eigen::VectorXd ext;            // k
  // Modes at z = 1 that the structure makes uncontrollable from r and from output
  // disturbances: parallel-rc's integrating Cfb beside the unit-DC memory 1/(1 - H) are two
  // integrators of the same e, and their difference never moves. Such a mode is reported
  // as marginal by the exact tests but neither grows nor appears in any closed-loop map.
  int hidden_modes_at_one = 0;
};

// The parts of a design that its structure's equations use: the structure's typed parts
// (FeedbackParts, PlugInRcParts, ... in variants/structure.h) behind a named view.
// Throws std::invalid_argument for an unknown structure or a missing block.
StructureParts ExtractParts(const ControllerDesign& d);

// Throws std::invalid_argument if a block cannot be made causal in the structure.
LoopModel BuildLoop(const ControllerDesign& d, const PlantModel& plant);

// Largest length (num + delay, den) of any block: the time span a grid must resolve.
int LongestBlockSpan(const LoopModel& loop);

// Smallest power of two >= max(min_size, oversample * span).
int GridSizeFor(int span, int oversample, int min_size);

}  // namespace rcbench
