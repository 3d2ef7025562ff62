// facet/file.cpp — see file.h.
#include "facet/file.h"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "facet/error.h"

namespace facet {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string read_input_file(const std::string& path, std::string_view what, size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(fmt::format("{}: no such {}", path, what));
  if (!S_ISREG(st.st_mode)) throw InputError(fmt::format("{}: not a regular file (a {} must be one)", path, what));
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open the {}: {}", path, what, std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))  // replaced between stat and open
    throw InputError(fmt::format("{}: not a regular file (a {} must be one)", path, what));
  if (size_t(st.st_size) > max_bytes)
    throw InputError(fmt::format("{}: {} bytes, more than the {} MiB a {} may have", path, st.st_size, max_bytes >> 20, what));
  std::string bytes(size_t(st.st_size), '\0');
  size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(fmt::format("{}: read error: {}", path, std::strerror(errno)));
    if (n == 0) break;  // shrank while being read
    got += size_t(n);
  }
  bytes.resize(got);
  return bytes;
}

namespace {

// ".NAME.facet-tmp-PID-N" beside the target: hidden, and named after the process that wrote it.
std::string temp_prefix(const std::filesystem::path& target) {
  return fmt::format(".{}.facet-tmp-", target.filename().string());
}

// Temporaries a killed run left behind (their process is gone) are removed.
void remove_stale_temporaries(const std::filesystem::path& target) {
  std::error_code ec;
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const std::string prefix = temp_prefix(target);
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove(it->path(), ec);
  }
}

}  // namespace

// The target: a symlink is written through (its target is replaced, the link stays); an existing
// file that is not regular (a device, a FIFO, a directory) is refused; an existing file keeps
// its permissions. The bytes go to a temporary beside the target, then rename() makes them
// appear at once.
void write_file_atomic(const std::string& path, std::string_view bytes) {
  std::error_code ec;
  std::filesystem::path target(path);
  if (std::filesystem::is_symlink(target, ec)) {
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(target, ec);
    if (ec) throw InputError(fmt::format("{}: cannot resolve the symbolic link: {}", path, ec.message()));
    target = resolved;
  }
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode))
    throw InputError(fmt::format("{}: not a regular file (a device, FIFO or directory): facet writes only regular files", path));
  remove_stale_temporaries(target);
  static std::atomic<long> counter{0};
  const std::filesystem::path tmp = target.parent_path() /
      fmt::format("{}{}-{}", temp_prefix(target), static_cast<long>(getpid()), counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  bool ok = !exists || ::fchmod(fd, st.st_mode & 07777) == 0;
  int err = ok ? 0 : errno;
  for (size_t done = 0; ok && done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false, err = errno;
    else done += size_t(n);
  }
  if (::close(fd) != 0 && ok) ok = false, err = errno;
  if (!ok) {
    ::unlink(tmp.c_str());
    throw InputError(fmt::format("{}: write failed: {}", path, std::strerror(err)));
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int rerr = errno;
    ::unlink(tmp.c_str());
    throw InputError(fmt::format("{}: cannot replace: {}", path, std::strerror(rerr)));
  }
}

void check_writable_destination(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(ENOENT)));
  if (access(dir.c_str(), W_OK) != 0) throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
}

}  // namespace facet
