#include "io/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace rcbench {
namespace {

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

const std::vector<double>& CsvTable::Column(const std::string& name) const {
  for (size_t j = 0; j < header.size(); ++j)
    if (header[j] == name) return columns[j];
  throw InputError(file, 1, name, "missing column (have: " + [&] {
    std::string s;
    for (const auto& h : header) s += (s.empty() ? "" : ",") + h;
    return s;
  }() + ")");
}

CsvTable ParseCsv(const std::string& text, const std::string& file,
                  const std::vector<std::string>& required) {
  CsvTable t;
  t.file = file;
  std::istringstream is(text);
  std::string raw;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(is, raw)) {
    ++line_no;
    const std::string line = Trim(raw);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto eq = line.find('=');
      if (!have_header && eq != std::string::npos)
        t.metadata[Trim(line.substr(1, eq - 1))] = Trim(line.substr(eq + 1));
      continue;
    }
    const auto cells = Split(line);
    if (!have_header) {
      t.header = cells;
      for (const auto& h : t.header)
        if (h.empty()) throw InputError(file, line_no, "", "empty column name in header");
      t.columns.assign(t.header.size(), {});
      have_header = true;
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError(file, line_no, "", "expected " + std::to_string(t.header.size()) +
                                              " columns, found " + std::to_string(cells.size()));
    for (size_t j = 0; j < cells.size(); ++j) {
      double v = 0.0;
      const char* b = cells[j].data();
      const char* e = b + cells[j].size();
      if (b != e && *b == '+') ++b;
      auto [ptr, ec] = std::from_chars(b, e, v);
      if (ec != std::errc() || ptr != e || cells[j].empty())
        throw InputError(file, line_no, t.header[j], "not a number: '" + cells[j] + "'");
      if (!std::isfinite(v))
        throw InputError(file, line_no, t.header[j], "must be finite, got '" + cells[j] + "'");
      t.columns[j].push_back(v);
    }
  }
  if (!have_header) throw InputError(file, 0, "", "empty file: no header line");
  for (const auto& name : required) (void)t.Column(name);
  if (t.rows() == 0) throw InputError(file, line_no, "", "no data rows");
  return t;
}

CsvTable ReadCsv(const std::string& path, const std::vector<std::string>& required) {
  return ParseCsv(ReadFile(path), path, required);
}

std::string FormatCsv(const std::vector<std::string>& header,
                      const std::vector<std::vector<double>>& columns,
                      const std::map<std::string, std::string>& metadata) {
  std::string out;
  for (const auto& [k, v] : metadata) out += "# " + k + " = " + v + "\n";
  for (size_t j = 0; j < header.size(); ++j) out += (j ? "," : "") + header[j];
  out += "\n";
  const size_t rows = columns.empty() ? 0 : columns[0].size();
  char buf[40];
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < columns.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.17g", columns[j][i]);
      if (j) out += ",";
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns,
              const std::map<std::string, std::string>& metadata) {
  WriteFileAtomic(path, FormatCsv(header, columns, metadata));
}

}  // namespace rcbench
