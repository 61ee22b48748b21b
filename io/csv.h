// Strict numeric CSV: a header line naming the columns, then rows of finite numbers.
// Lines starting with '#' are comments; "# key = value" comment lines before the
// header, key of [A-Za-z_][A-Za-z0-9_.]*, are returned as metadata (e.g.
// "# sample_rate_hz = 10000"; a key given twice is an error); other comments are prose.
//   CsvTable t = ReadCsv("uy.csv", {"u", "y"});
//   const std::vector<double>& u = t.Column("u");
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rcbench {

struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // columns[j][i]: row i of column j
  std::map<std::string, std::string> metadata;
  std::map<std::string, int> metadata_lines;  // line of each metadata key
  int header_line = 1;                        // line of the header (after metadata)
  std::vector<int> row_lines;                 // line of each data row (comments skipped)
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  const std::vector<double>& Column(const std::string& name) const;  // throws InputError
};

// Parses text; `file` is used only in error messages. Every name in `required` must be a
// column. Throws InputError (file, line, field) on malformed numbers, NaN/Inf, wrong
// column counts, a missing, numeric or duplicated header, NUL bytes, duplicate metadata
// keys or no data rows.
CsvTable ParseCsv(const std::string& text, const std::string& file,
                  const std::vector<std::string>& required);
CsvTable ReadCsv(const std::string& path, const std::vector<std::string>& required);

// A metadata value as a finite number in [lo, hi]; nullopt if the key is absent. Throws
// InputError (file, line of the key, key) if it is not a number or out of range.
std::optional<double> MetadataNumber(const CsvTable& t, const std::string& key, double lo,
                                     double hi);
// The same for a count (period_samples): a whole number in [lo, hi]; 250.7 is refused.
std::optional<long> MetadataInteger(const CsvTable& t, const std::string& key, long lo, long hi);

// Throws InputError (file, the row's line, column) unless every value of the column has
// |v| <= limit (a sample of 1e200 passed as finite and overflowed the ETFE's variances).
void CheckColumnMagnitude(const CsvTable& t, const std::string& column, double limit);

// Writes columns with a header (and metadata as "# key = value" lines), 17 significant
// digits, atomically. Throws std::invalid_argument if the header and columns do not
// conform. Non-finite values are written as "nan"/"inf" (ParseCsv rejects them).
void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns,
              const std::map<std::string, std::string>& metadata = {});
std::string FormatCsv(const std::vector<std::string>& header,
                      const std::vector<std::vector<double>>& columns,
                      const std::map<std::string, std::string>& metadata = {});

}  // namespace rcbench
