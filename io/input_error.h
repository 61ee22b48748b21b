// The one exception type for bad user input: it names the file, the line (0 if not
// applicable), the field and what was allowed. The CLI maps it to exit code 2.
//   throw InputError("uy.csv", 12, "y", "must be finite, got nan");
#pragma once

#include <stdexcept>
#include <string>

namespace rcbench {

class InputError : public std::invalid_argument {
 public:
  InputError(std::string file, int line, std::string field, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

}  // namespace rcbench
