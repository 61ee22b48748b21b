#include "io/input_error.h"

namespace rcbench {
namespace {
std::string Format(const std::string& file, int line, const std::string& field,
                   const std::string& what) {
  std::string s;
  s.reserve(file.size() + field.size() + what.size() + 32);
  s.append(file);
  if (line > 0) s.append(":").append(std::to_string(line));
  if (!field.empty()) s.append(": field '").append(field).append("'");
  s.append(": ").append(what);
  return s;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& what)
    : std::invalid_argument(Format(file, line, field, what)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

}  // namespace rcbench
