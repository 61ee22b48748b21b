// The report as data: sections of paragraphs, tables and figures, rendered to HTML
// (index.html, offline, figures as files beside it) and Markdown (summary.md).
//   Document doc{"rcbench report"};
//   Section& s = doc.AddSection("plant", "Plant and identification");
//   s.tables.push_back(table);  s.figures.push_back({"fig5", "...", "fig5.svg", "fig5.png"});
//   WriteFileAtomic(dir + "/index.html", RenderHtml(doc));
// A numeric table cell may carry the id of the value it shows in results.json
// (`result_id`), so tests can check that the tables and results.json agree.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rcbench {

struct Cell {
  std::string text;
  std::optional<double> value;  // the number the text shows (absent for words)
  std::string result_id;        // the id of `value` in results.json ("" if not there)
  int significant_digits = 0;   // how `text` was formatted from `value` (0: not a number)
  std::string css;              // "pass" | "fail" | "" (colouring only)
};

// Formatting shared by the HTML and markdown writers and the tests (%.*g).
std::string FormatNumber(double v, int significant_digits);
Cell NumberCell(double v, int significant_digits = 4, std::string result_id = "");
Cell TextCell(std::string text, std::string css = "");
Cell VerdictCell(bool pass);

struct Table {
  std::string id;       // unique in the document, used as the HTML id
  std::string caption;  // "Table I. ..." (plain text)
  std::vector<std::string> header;
  std::vector<std::vector<Cell>> rows;
  std::string note;  // below the table (plain text)
};

struct FigureRef {
  std::string id;                       // unique, also the file stem
  std::string caption;                  // plain text
  std::string svg;                      // file name relative to the report directory
  std::string png;                      // file name relative to the report directory ("" if none)
  std::vector<std::string> data_files;  // CSV behind the figure, relative names
};

struct Section {
  std::string id, title;
  std::vector<std::string> paragraphs;  // plain text (escaped on output)
  std::vector<Table> tables;
  std::vector<FigureRef> figures;
  std::vector<std::string> notes;  // "not available in this build" and similar, shown boxed
};

struct Document {
  std::string title;
  std::string subtitle;                   // one line under the title
  std::vector<std::string> key_findings;  // bullet list at the top
  std::vector<Section> sections;
  std::vector<std::pair<std::string, std::string>> files;  // (name, what) listed at the end

  Section& AddSection(std::string id, std::string title);
};

std::string EscapeHtml(const std::string& s);

// index.html: one self-contained page (inline CSS, a small script that marks every <img>
// with data-loaded="yes|no" and records script errors in body[data-errors]).
std::string RenderHtml(const Document& doc);
// summary.md: the same text and tables; figures as links to their PNG/SVG.
std::string RenderMarkdown(const Document& doc);

}  // namespace rcbench
