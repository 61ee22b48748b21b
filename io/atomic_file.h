// Atomic output: write to "<path>.tmp.<pid>", flush, then rename over <path>, so a
// failure never leaves a half-written result.
//   WriteFileAtomic("model.json", text);
#pragma once

#include <string>

namespace rcbench {

// Throws std::runtime_error naming the path on any failure; the target is untouched.
void WriteFileAtomic(const std::string& path, const std::string& contents);
std::string ReadFile(const std::string& path);  // throws InputError if unreadable

}  // namespace rcbench
