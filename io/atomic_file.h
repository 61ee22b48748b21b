// Atomic output: write to a unique "<path>.tmp.<pid>.<n>", fsync, then rename over
// <path>, so a failure never leaves a half-written result and an existing file stays
// intact until the new one is complete.
//   WriteFileAtomic("model.json", text);
#pragma once

#include <string>
#include <vector>

namespace rcbench {

// An input file as named on the command line, for CheckOutputFile: {"--data", "uy.csv"}.
struct NamedInput {
  std::string flag, path;
};

// Checked before any work, so that a bad output path costs no computation: `path` (given
// as `flag`, e.g. "--out") is not empty, not a directory, device, FIFO or socket, lies in
// an existing writable directory (a file is created and removed there to find out), and is
// not the same file as any existing input (filesystem identity: links and "./" count).
// Throws std::invalid_argument naming the flag and the path (exit 2).
void CheckOutputFile(const std::string& flag, const std::string& path,
                     const std::vector<NamedInput>& inputs = {});
// The same for an output directory that is replaced as a whole (rcbench report --out):
// its parent is an existing writable directory and no input lies inside it.
void CheckOutputDirectory(const std::string& flag, const std::string& path,
                          const std::vector<NamedInput>& inputs = {});

// Throws InputError naming the path if it cannot name a file (empty, a directory, its
// directory missing or not writable: a usage error, exit 2), and std::runtime_error naming
// the path on an I/O failure (disk full, file-size limit: a CLI ignores SIGXFSZ to get
// EFBIG). Either way the target is untouched and the temporary file removed.
void WriteFileAtomic(const std::string& path, const std::string& contents);
// Whole file as bytes. Throws InputError naming the path if it is missing, a directory,
// unreadable or larger than 2 GiB.
std::string ReadFile(const std::string& path);

}  // namespace rcbench
