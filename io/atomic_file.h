// Atomic output: write to a unique "<path>.tmp.<pid>.<n>", fsync, then rename over
// <path>, so a failure never leaves a half-written result and an existing file stays
// intact until the new one is complete.
//   WriteFileAtomic("model.json", text);
#pragma once

#include <string>

namespace rcbench {

// Throws InputError naming the path if it cannot name a file (empty, a directory, or its
// directory does not exist: a usage error, exit 2), and std::runtime_error naming the
// path on an I/O failure (disk full, file-size limit, permissions). Either way the target
// is untouched and the temporary file removed.
void WriteFileAtomic(const std::string& path, const std::string& contents);
// Whole file as bytes. Throws InputError naming the path if it is missing, a directory,
// unreadable or larger than 2 GiB.
std::string ReadFile(const std::string& path);

}  // namespace rcbench
