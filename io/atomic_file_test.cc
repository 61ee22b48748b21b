#include "io/atomic_file.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "io/input_error.h"

namespace rcbench {
namespace {

namespace fs = std::filesystem;

// A fresh scratch directory under the build dir (RCBENCH_BUILD_DIR) or the temp dir.
fs::path ScratchDir(const std::string& name) {
  const char* build = std::getenv("RCBENCH_BUILD_DIR");
  const fs::path base = build ? fs::path(build) / "test-scratch" : fs::temp_directory_path();
  const fs::path dir = base / ("io-atomic-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

size_t EntriesIn(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST_CASE("atomic file: writes, replaces and reads back", "[io][atomic]") {
  const fs::path dir = ScratchDir("basic");
  const std::string path = (dir / "out.txt").string();
  WriteFileAtomic(path, "first");
  CHECK(ReadFile(path) == "first");
  WriteFileAtomic(path, std::string("sec\0ond", 7));
  CHECK(ReadFile(path) == std::string("sec\0ond", 7));
  WriteFileAtomic(path, "");
  CHECK(ReadFile(path).empty());
  CHECK(EntriesIn(dir) == 1);  // no temporary left behind
}

TEST_CASE("atomic file: failures leave the target intact and no temporary", "[io][atomic]") {
  const fs::path dir = ScratchDir("fail");
  CHECK_THROWS_WITH(WriteFileAtomic((dir / "missing" / "x.json").string(), "x"),
                    Catch::Contains("missing/x.json") && Catch::Contains("does not exist"));
  CHECK_THROWS_AS(WriteFileAtomic((dir / "missing" / "x.json").string(), "x"), InputError);
  fs::create_directory(dir / "sub");
  CHECK_THROWS_WITH(WriteFileAtomic((dir / "sub").string(), "x"), Catch::Contains("directory"));
  CHECK(fs::is_directory(dir / "sub"));
  CHECK_THROWS_AS(WriteFileAtomic("", "x"), InputError);
  CHECK(EntriesIn(dir) == 1);
}

TEST_CASE("atomic file: a write that fails midway keeps the old file", "[io][atomic]") {
  // Fault injection: a file-size limit makes write() fail with EFBIG after 4 KiB.
  const fs::path dir = ScratchDir("efbig");
  const std::string path = (dir / "results.json").string();
  WriteFileAtomic(path, "old contents");
  struct rlimit old_limit;
  REQUIRE(getrlimit(RLIMIT_FSIZE, &old_limit) == 0);
  const auto old_handler = signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old_limit;
  small.rlim_cur = 4096;
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  bool threw = false;
  std::string message;
  try {
    WriteFileAtomic(path, std::string(1 << 20, 'x'));
  } catch (const std::runtime_error& e) {
    threw = true;
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  signal(SIGXFSZ, old_handler);
  CHECK(threw);
  CHECK_THAT(message, Catch::Contains("write failed"));
  CHECK(ReadFile(path) == "old contents");
  CHECK(EntriesIn(dir) == 1);
}

TEST_CASE("atomic file: a symlink's target is replaced, a FIFO is refused, modes are kept",
          "[io][atomic]") {
  const fs::path dir = ScratchDir("special");
  // A link: the file it names gets the new contents and the link stays a link (rename over
  // the link replaced the link with a plain file and left the target stale).
  const fs::path target = dir / "real.json", link = dir / "link.json";
  WriteFileAtomic(target.string(), "old");
  fs::create_symlink("real.json", link);
  WriteFileAtomic(link.string(), "new");
  CHECK(fs::is_symlink(link));
  CHECK(ReadFile(target.string()) == "new");
  // A dangling link names itself.
  fs::create_symlink("missing/x.json", dir / "dangling.json");
  CHECK_THROWS_AS(WriteFileAtomic((dir / "dangling.json").string(), "x"), InputError);
  // A FIFO (as /dev/null, a device) is not swapped for a regular file.
  const fs::path fifo = dir / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH(WriteFileAtomic(fifo.string(), "x"),
                    Catch::Contains("not a regular file") && Catch::Contains("pipe"));
  CHECK(fs::is_fifo(fifo));
  // The replaced file's permissions are kept.
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write);
  WriteFileAtomic(target.string(), "newer");
  CHECK(fs::status(target).permissions() == (fs::perms::owner_read | fs::perms::owner_write));
  CHECK(ReadFile(link.string()) == "newer");
  CHECK(EntriesIn(dir) == 4);  // real, link, dangling, pipe: no temporary left
}

TEST_CASE("atomic file: ReadFile names the path of what it cannot read", "[io][atomic]") {
  const fs::path dir = ScratchDir("read");
  try {
    ReadFile((dir / "nope.csv").string());
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.file() == (dir / "nope.csv").string());
  }
  CHECK_THROWS_WITH(ReadFile(dir.string()), Catch::Contains("directory"));
  CHECK_THROWS_AS(ReadFile(""), InputError);
}

}  // namespace
}  // namespace rcbench
