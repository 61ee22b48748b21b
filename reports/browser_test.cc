// The report as a reader sees it: index.html rendered by headless Chromium (Debian
// `chromium`), run without a sandbox because CI runs as root.
#include <catch2/catch.hpp>
#include <filesystem>
#include <regex>
#include <set>
#include <string>

#include "io/atomic_file.h"
#include "reports/gnuplot.h"
#include "reports/test_fixture.h"

namespace rcbench {
namespace {

namespace fs = std::filesystem;

std::string Attr(const std::string& tag, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag, m, re) ? m[1].str() : "";
}

// Runs chromium headless with extra arguments on file://index; returns its exit status and
// stdout (the dumped DOM).
int Chromium(const std::string& dir, const std::vector<std::string>& args, std::string& out) {
  const std::string log = dir + "/../chromium.log";
  std::error_code ec;
  fs::remove(log, ec);
  std::vector<std::string> argv{"chromium",
                                "--headless",
                                "--no-sandbox",
                                "--disable-gpu",
                                "--disable-dev-shm-usage",
                                "--virtual-time-budget=5000"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back("file://" + dir + "/index.html");
  const int rc = RunProgram(argv, dir, log);
  out = fs::exists(log) ? ReadFile(log) : "";
  return rc;
}

}  // namespace

TEST_CASE("report in headless Chromium: loads without errors, every figure shows",
          "[report][browser]") {
  const std::string dir = testing::ReducedReportDir();
  std::string dom;
  REQUIRE(Chromium(dir, {"--dump-dom"}, dom) == 0);
  // The page's own script marks the body once everything has loaded.
  const std::regex body("<body([^>]*)>");
  std::smatch m;
  REQUIRE(std::regex_search(dom, m, body));
  const std::string b = m[1].str();
  CHECK(Attr(b, "data-ready") == "yes");
  CHECK(Attr(b, "data-errors") == "0");
  const int images = std::stoi(Attr(b, "data-images").empty() ? "0" : Attr(b, "data-images"));
  CHECK(images >= 10);
  CHECK(Attr(b, "data-images-loaded") == std::to_string(images));

  // Every <img> resolved to a non-empty file, and every linked file exists.
  const std::regex img("<img([^>]*)>");
  int checked = 0;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), img); it != std::sregex_iterator();
       ++it) {
    const std::string tag = (*it)[1].str();
    INFO(tag);
    CHECK(Attr(tag, "data-loaded") == "yes");
    const fs::path f = fs::path(dir) / Attr(tag, "src");
    REQUIRE(fs::exists(f));
    CHECK(fs::file_size(f) > 1000);
    ++checked;
  }
  CHECK(checked == images);
  const std::regex href("href=\"([^\"#][^\"]*)\"");
  std::set<std::string> links;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), href); it != std::sregex_iterator();
       ++it)
    links.insert((*it)[1].str());
  CHECK(links.size() > 20);
  for (const auto& l : links) {
    INFO(l);
    CHECK(fs::exists(fs::path(dir) / l));
    CHECK(fs::file_size(fs::path(dir) / l) > 0);
  }

  // Every table holds numbers: at least one numeric cell per table.
  const std::regex table("<table[^>]*>([\\s\\S]*?)</table>");
  int tables = 0;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), table); it != std::sregex_iterator();
       ++it) {
    ++tables;
    const std::string t = (*it)[1].str();
    INFO(t.substr(0, 200));
    CHECK(std::regex_search(t, std::regex("<td class=\"num[^\"]*\"[^>]*>-?[0-9]")));
  }
  CHECK(tables >= 8);

  // A screenshot for a human check (build dir, not asserted beyond being written).
  std::string shot_log;
  const std::string shot = testing::TestOutputRoot() + "/screenshot.png";
  CHECK(Chromium(dir, {"--screenshot=" + shot, "--window-size=1200,3000", "--hide-scrollbars"},
                 shot_log) == 0);
  CHECK(fs::exists(shot));
}

}  // namespace rcbench
