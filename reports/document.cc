#include "reports/document.h"

#include <cmath>
#include <sstream>

#include "core/format.h"

namespace rcbench {

std::string FormatNumber(double v, int significant_digits) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatSignificant(v, significant_digits);
}

Cell NumberCell(double v, int significant_digits, std::string result_id) {
  Cell c;
  c.text = FormatNumber(v, significant_digits);
  c.value = v;
  c.result_id = std::move(result_id);
  c.significant_digits = significant_digits;
  return c;
}

Cell TextCell(std::string text, std::string css) {
  Cell c;
  c.text = std::move(text);
  c.css = std::move(css);
  return c;
}

Cell VerdictCell(bool pass) { return TextCell(pass ? "pass" : "FAIL", pass ? "pass" : "fail"); }

Section& Document::AddSection(std::string id, std::string title) {
  sections.push_back(Section{std::move(id), std::move(title), {}, {}, {}, {}});
  return sections.back();
}

std::string EscapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

namespace {

constexpr const char* kCss = R"css(
body { font-family: "DejaVu Serif", Georgia, serif; max-width: 1100px; margin: 2em auto;
       padding: 0 1.5em; color: #1a1a1a; line-height: 1.45; }
h1 { font-size: 1.8em; margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #bbb; padding-bottom: 0.2em; margin-top: 2em; }
.subtitle { color: #555; margin-top: 0; }
nav ol { columns: 2; font-size: 0.95em; }
table { border-collapse: collapse; margin: 1em 0 0.3em 0; font-size: 0.9em;
        font-family: "DejaVu Sans", Arial, sans-serif; }
caption { caption-side: top; text-align: left; font-weight: bold; padding-bottom: 0.3em;
          font-family: "DejaVu Serif", Georgia, serif; }
th, td { border-top: 1px solid #ccc; border-bottom: 1px solid #ccc; padding: 0.25em 0.7em; }
th { background: #f0f0f0; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.pass { color: #176117; font-weight: bold; }
td.fail { color: #b00000; font-weight: bold; }
.tnote { font-size: 0.85em; color: #444; margin-top: 0; max-width: 60em; }
figure { margin: 1.2em 0; display: inline-block; vertical-align: top; width: 100%; }
figure img { width: 100%; max-width: 900px; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #333; max-width: 900px; }
.note { background: #fff6d6; border-left: 4px solid #e0b000; padding: 0.4em 0.8em; margin: 0.8em 0; }
.findings li { margin-bottom: 0.3em; }
code { font-size: 0.95em; }
)css";

// Marks each image loaded or not and counts script errors, so a headless browser's
// dumped DOM shows what a reader would have seen.
constexpr const char* kScript = R"js(
window.rcbenchErrors = 0;
window.addEventListener('error', function () {
  window.rcbenchErrors++;
  document.body.setAttribute('data-errors', String(window.rcbenchErrors));
}, true);
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    var good = imgs[i].complete && imgs[i].naturalWidth > 0;
    imgs[i].setAttribute('data-loaded', good ? 'yes' : 'no');
    if (good) ok++;
  }
  document.body.setAttribute('data-images', String(imgs.length));
  document.body.setAttribute('data-images-loaded', String(ok));
  document.body.setAttribute('data-errors', String(window.rcbenchErrors));
  document.body.setAttribute('data-ready', 'yes');
});
)js";

void HtmlTable(std::ostringstream& o, const Table& t, int number) {
  o << "<table id=\"" << EscapeHtml(t.id) << "\">\n<caption>Table " << number << ". "
    << EscapeHtml(t.caption) << "</caption>\n<thead><tr>";
  for (const auto& h : t.header) o << "<th>" << EscapeHtml(h) << "</th>";
  o << "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    o << "<tr>";
    for (const auto& c : row) {
      std::string cls = c.value ? "num" : "";
      if (!c.css.empty()) cls += (cls.empty() ? "" : " ") + c.css;
      o << "<td";
      if (!cls.empty()) o << " class=\"" << cls << "\"";
      if (c.value) {
        o << " data-value=\"" << FormatNumber(*c.value, 17) << "\" data-digits=\""
          << c.significant_digits << "\"";
        if (!c.result_id.empty()) o << " data-result-id=\"" << EscapeHtml(c.result_id) << "\"";
      }
      o << ">" << EscapeHtml(c.text) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</tbody>\n</table>\n";
  if (!t.note.empty()) o << "<p class=\"tnote\">" << EscapeHtml(t.note) << "</p>\n";
}

std::string MdEscape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|')
      out += "\\|";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

}  // namespace

std::string RenderHtml(const Document& doc) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << EscapeHtml(doc.title) << "</title>\n<style>" << kCss << "</style>\n<script>" << kScript
    << "</script>\n</head>\n<body>\n";
  o << "<h1>" << EscapeHtml(doc.title) << "</h1>\n";
  if (!doc.subtitle.empty()) o << "<p class=\"subtitle\">" << EscapeHtml(doc.subtitle) << "</p>\n";
  if (!doc.key_findings.empty()) {
    o << "<h2 id=\"findings\">Key findings</h2>\n<ul class=\"findings\">\n";
    for (const auto& f : doc.key_findings) o << "<li>" << EscapeHtml(f) << "</li>\n";
    o << "</ul>\n";
  }
  o << "<nav><h2>Contents</h2><ol>\n";
  for (const auto& s : doc.sections)
    o << "<li><a href=\"#" << EscapeHtml(s.id) << "\">" << EscapeHtml(s.title) << "</a></li>\n";
  o << "</ol></nav>\n";
  int section_no = 0, table_no = 0, figure_no = 0;
  for (const auto& s : doc.sections) {
    ++section_no;
    o << "<section>\n<h2 id=\"" << EscapeHtml(s.id) << "\">" << section_no << ". "
      << EscapeHtml(s.title) << "</h2>\n";
    for (const auto& n : s.notes) o << "<div class=\"note\">" << EscapeHtml(n) << "</div>\n";
    for (const auto& p : s.paragraphs) o << "<p>" << EscapeHtml(p) << "</p>\n";
    for (const auto& t : s.tables) HtmlTable(o, t, ++table_no);
    for (const auto& f : s.figures) {
      o << "<figure id=\"" << EscapeHtml(f.id) << "\">\n<img src=\"" << EscapeHtml(f.svg)
        << "\" alt=\"" << EscapeHtml(f.caption) << "\">\n<figcaption><b>Figure " << ++figure_no
        << ".</b> " << EscapeHtml(f.caption);
      o << " <span class=\"files\">[";
      bool first = true;
      if (!f.png.empty()) {
        o << "<a href=\"" << EscapeHtml(f.png) << "\">png</a>";
        first = false;
      }
      for (const auto& d : f.data_files) {
        o << (first ? "" : ", ") << "<a href=\"" << EscapeHtml(d) << "\">" << EscapeHtml(d)
          << "</a>";
        first = false;
      }
      o << "]</span></figcaption>\n</figure>\n";
    }
    o << "</section>\n";
  }
  if (!doc.files.empty()) {
    o << "<h2 id=\"files\">Files</h2>\n<ul>\n";
    for (const auto& [name, what] : doc.files)
      o << "<li><a href=\"" << EscapeHtml(name) << "\"><code>" << EscapeHtml(name)
        << "</code></a>: " << EscapeHtml(what) << "</li>\n";
    o << "</ul>\n";
  }
  o << "</body>\n</html>\n";
  return o.str();
}

std::string RenderMarkdown(const Document& doc) {
  std::ostringstream o;
  o << "# " << doc.title << "\n\n";
  if (!doc.subtitle.empty()) o << doc.subtitle << "\n\n";
  if (!doc.key_findings.empty()) {
    o << "## Key findings\n\n";
    for (const auto& f : doc.key_findings) o << "- " << f << "\n";
    o << "\n";
  }
  int section_no = 0, table_no = 0, figure_no = 0;
  for (const auto& s : doc.sections) {
    ++section_no;
    o << "## " << section_no << ". " << s.title << "\n\n";
    for (const auto& n : s.notes) o << "> **Note.** " << n << "\n\n";
    for (const auto& p : s.paragraphs) o << p << "\n\n";
    for (const auto& t : s.tables) {
      o << "**Table " << ++table_no << ". " << MdEscape(t.caption) << "**\n\n|";
      for (const auto& h : t.header) o << " " << MdEscape(h) << " |";
      o << "\n|";
      for (size_t j = 0; j < t.header.size(); ++j) o << "---|";
      o << "\n";
      for (const auto& row : t.rows) {
        o << "|";
        for (const auto& c : row) o << " " << MdEscape(c.text) << " |";
        o << "\n";
      }
      o << "\n";
      if (!t.note.empty()) o << "*" << MdEscape(t.note) << "*\n\n";
    }
    for (const auto& f : s.figures)
      o << "- Figure " << ++figure_no << ": [" << MdEscape(f.caption) << "]("
        << (f.png.empty() ? f.svg : f.png) << ")\n";
    if (!s.figures.empty()) o << "\n";
  }
  return o.str();
}

}  // namespace rcbench
