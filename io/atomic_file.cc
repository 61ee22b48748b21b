#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "io/input_error.h"

namespace rcbench {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

// Unique within the process (counter) and across processes (pid).
std::string TempName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

std::string DirectoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

bool WriteAll(int fd, const std::string& contents) {
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

void WriteFileAtomic(const std::string& given_path, const std::string& contents) {
  // Bad output paths are usage errors (InputError, exit 2); I/O failures are runtime errors.
  if (given_path.empty()) throw InputError("(empty path)", 0, "", "no output file given");
  std::string path = given_path;
  struct stat st;
  // A symbolic link is followed: the file it names is replaced, the link stays (a rename
  // over the link would replace the link itself and leave its target stale).
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    char* real = ::realpath(path.c_str(), nullptr);
    if (!real)
      throw InputError(given_path, 0, "",
                       "is a symbolic link whose target cannot be resolved: " + ErrnoText(errno));
    path = real;
    std::free(real);
  }
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode))
    throw InputError(given_path, 0, "", "is a directory, cannot write a file there");
  // A device, FIFO or socket is not replaced by a file (as root, --out /dev/null would turn
  // the system's /dev/null into a regular file).
  if (exists && !S_ISREG(st.st_mode))
    throw InputError(given_path, 0, "",
                     "is not a regular file (a device, FIFO or socket); outputs are written "
                     "to regular files only");
  const mode_t old_mode = st.st_mode & 07777;
  const std::string dir = DirectoryOf(path);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InputError(path, 0, "", "output directory '" + dir + "' does not exist");
  const std::string tmp = TempName(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0)
    throw std::runtime_error(path + ": cannot open for writing (" + tmp + "): " + ErrnoText(errno));
  int err = 0;
  // The replaced file's permission bits are kept (a new file gets 0666 less the umask).
  if (exists && ::fchmod(fd, old_mode) != 0) err = errno;
  if (err == 0 && (!WriteAll(fd, contents) || ::fsync(fd) != 0)) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": write failed: " + ErrnoText(err) +
                             " (the previous file, if any, is untouched)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": rename failed: " + ErrnoText(err));
  }
  // Make the rename itself durable; failure here leaves a complete file, so it is ignored.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    (void)::fsync(dir_fd);
    ::close(dir_fd);
  }
}

std::string ReadFile(const std::string& path) {
  if (path.empty()) throw InputError("(empty path)", 0, "", "no input file given");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, 0, "", "cannot open file for reading: " + ErrnoText(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, "", "is a directory, not a file");
  constexpr off_t kMaxInputBytes = off_t{1} << 31;  // 2 GiB: far above any real data set
  if (S_ISREG(st.st_mode) && st.st_size > kMaxInputBytes)
    throw InputError(path, 0, "", "file is larger than 2 GiB");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, "", "cannot open file for reading: " + ErrnoText(errno));
  std::string out;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    out.append(buf, n);
    if (out.size() > static_cast<size_t>(kMaxInputBytes)) {
      std::fclose(f);
      throw InputError(path, 0, "", "input is larger than 2 GiB");
    }
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path, 0, "", "read failed: " + ErrnoText(err));
  return out;
}

}  // namespace rcbench
