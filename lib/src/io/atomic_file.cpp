#include "arcik/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <system_error>
#include <thread>

namespace arcik {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw Error("cannot " + what + " '" + path + "': " + std::strerror(err));
}

// This host's name reduced to [A-Za-z0-9_-] (it sits between '@' and '.' in temporary names).
const std::string& hostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) return std::string("localhost");
    std::string t;
    for (const char* c = name; *c && t.size() < 32; ++c)
      if (std::isalnum(static_cast<unsigned char>(*c)) || *c == '-' || *c == '_') t += *c;
    return t.empty() ? std::string("localhost") : t;
  }();
  return tag;
}

fs::path directoryOf(const fs::path& target) { return target.has_parent_path() ? target.parent_path() : fs::path("."); }

// What lstat says a non-regular file is, "" for a regular file.
const char* kindOf(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISLNK(mode)) return "a symbolic link (outputs are never written through one; name its target)";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device, not a regular file";
  if (S_ISFIFO(mode)) return "a named pipe (FIFO), not a regular file";
  if (S_ISSOCK(mode)) return "a socket, not a regular file";
  return "not a regular file";
}

// Throws when `path` exists and is anything but a regular file (a library user writing to
// /dev/null or through a symlink would otherwise replace it by the rename).
void requireReplaceable(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;
  const char* kind = kindOf(st.st_mode);
  if (*kind) throw OutputPathError("cannot write '" + path + "': it is " + kind);
}

bool allHex(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// The pid of a temporary of ours for `name` (`rest` is what follows ".<name>.tmp."), or -1.
long temporaryOwner(const std::string& rest) {
  std::size_t i = 0;
  while (i < rest.size() && std::isdigit(static_cast<unsigned char>(rest[i]))) ++i;
  if (i == 0 || i > 9) return -1;
  const long pid = std::stol(rest.substr(0, i));
  std::size_t j = i;
  if (j < rest.size() && rest[j] == '@') {  // @host, ours only
    const std::size_t dot = rest.find('.', j + 1);
    if (dot == std::string::npos || rest.compare(j + 1, dot - j - 1, hostTag()) != 0) return -1;
    j = dot;
  }
  // .<thread hex>.<clock hex>.<attempt>[extension]
  std::string fields[3];
  for (auto& f : fields) {
    if (j >= rest.size() || rest[j] != '.') return -1;
    const std::size_t end = rest.find('.', j + 1);
    f = rest.substr(j + 1, end == std::string::npos ? std::string::npos : end - j - 1);
    j = end == std::string::npos ? rest.size() : end;
  }
  if (!allHex(fields[0]) || !allHex(fields[1]) || fields[2].empty()) return -1;
  for (char c : fields[2])
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  return pid;
}

bool processAlive(long pid) {
  if (pid <= 0) return true;  // never guess about pid 0 / process groups
  if (pid == static_cast<long>(::getpid())) return true;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string describeErrno(int err) { return std::strerror(err); }

}  // namespace

std::string temporaryPathFor(const std::string& path, const std::string& extension) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const std::size_t thread_hash = std::hash<std::thread::id>{}(std::this_thread::get_id());
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  char suffix[160];
  std::snprintf(suffix, sizeof suffix, ".tmp.%ld@%s.%zx.%llx.%u", static_cast<long>(::getpid()), hostTag().c_str(),
                thread_hash, static_cast<unsigned long long>(ticks), counter.fetch_add(1) % 1000000u);
  return (directoryOf(target) / ("." + target.filename().string() + suffix + extension)).string();
}

std::size_t removeStaleTemporaries(const std::string& path) {
  std::size_t removed = 0;
  try {
    const fs::path target(path);
    const std::string prefix = "." + target.filename().string() + ".tmp.";
    if (target.filename().empty()) return 0;
    std::error_code ec;
    for (fs::directory_iterator it(directoryOf(target), ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      const long pid = temporaryOwner(name.substr(prefix.size()));
      if (pid < 0 || processAlive(pid)) continue;
      struct stat st {};
      const std::string full = it->path().string();
      if (::lstat(full.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid()) continue;
      if (::unlink(full.c_str()) == 0) ++removed;
    }
  } catch (...) {
    // Best effort: a directory that cannot be listed keeps its files.
  }
  return removed;
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw Error("cannot write '': empty path");
  const fs::path target(path_);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) fail("create the directory of", path_, ec.value());
  }
  requireReplaceable(path_);
  removeStaleTemporaries(path_);
  // A unique name beside the target (same file system, so rename is atomic). O_EXCL with a
  // name from pid, host, thread and clock instead of mkstemp, so the file gets 0666 & ~umask.
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    tmp_ = temporaryPathFor(path_);
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) fail("create a temporary file for", path_, errno);
  }
  if (fd_ < 0) fail("create a temporary file for", path_, EEXIST);
  buffer_.reserve(kBufferBytes);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::abandon(const char* what, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  fail(what, path_, err);
}

void AtomicFileWriter::flushBuffer() {
  writeAll(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFileWriter::writeAll(const char* data, std::size_t left) {
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write", errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
    written_ += static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::append(std::string_view chunk) {
  if (fd_ < 0) throw Error("cannot write '" + path_ + "': the file was already committed or abandoned");
  if (buffer_.size() + chunk.size() > kBufferBytes) flushBuffer();
  if (chunk.size() >= kBufferBytes) {  // large: straight through, no copy
    writeAll(chunk.data(), chunk.size());
  } else {
    buffer_.append(chunk.data(), chunk.size());
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw Error("cannot write '" + path_ + "': the file was already committed or abandoned");
  flushBuffer();
  if (::fsync(fd_) != 0) abandon("flush", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail("close", path_, err);
  }
  try {
    requireReplaceable(path_);  // again: the path may have changed since the start
  } catch (...) {
    ::unlink(tmp_.c_str());
    throw;
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail("rename a temporary file onto", path_, err);
  }
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  AtomicFileWriter out(path);
  out.append(contents);
  out.commit();
}

namespace {

// A file by device and inode when it exists, and by normalised absolute path always (so that
// `x/../r.json` with no `x` yet is still `r.json`).
struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  mode_t mode = 0;
  std::string normal;

  bool sameAs(const Identity& o) const {
    return (exists && o.exists && dev == o.dev && ino == o.ino) || normal == o.normal;
  }
};

Identity identityOf(const std::string& path, bool follow) {
  Identity id;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  id.normal = (ec ? fs::path(path) : fs::weakly_canonical(abs, ec)).lexically_normal().string();
  if (ec) id.normal = abs.lexically_normal().string();
  struct stat st {};
  const auto look = [&](const std::string& p) { return (follow ? ::stat(p.c_str(), &st) : ::lstat(p.c_str(), &st)) == 0; };
  if (look(path) || look(id.normal)) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
    id.mode = st.st_mode;
  }
  return id;
}

}  // namespace

void checkOutputs(const std::vector<OutputSpec>& outputs, const std::vector<std::string>& inputs) {
  auto name = [](const OutputSpec& o) { return o.label + " '" + o.path + "'"; };
  std::vector<Identity> in_ids;
  std::vector<std::string> in_names;
  for (const std::string& in : inputs)
    if (!in.empty()) {
      in_ids.push_back(identityOf(in, true));
      in_names.push_back(in);
    }
  std::vector<Identity> ids;
  for (const OutputSpec& o : outputs) {
    if (o.path.empty()) throw OutputPathError(o.label + ": the path is empty");
    const fs::path target(o.path);
    if (target.filename().empty() || target.filename() == "." || target.filename() == "..")
      throw OutputPathError(name(o) + ": names a directory, not a file");
    struct stat st {};
    if (::lstat(o.path.c_str(), &st) != 0 && errno != ENOENT && errno != ENOTDIR)
      throw OutputPathError(name(o) + ": " + describeErrno(errno));
    const Identity id = identityOf(o.path, false);
    if (id.exists && *kindOf(id.mode)) throw OutputPathError(name(o) + ": is " + kindOf(id.mode));
    // The nearest existing ancestor must be a directory this process can write into.
    fs::path dir = directoryOf(target);
    for (int depth = 0; depth < 4096; ++depth) {
      struct stat ds {};
      if (::stat(dir.c_str(), &ds) == 0) {
        if (!S_ISDIR(ds.st_mode))
          throw OutputPathError(name(o) + ": '" + dir.string() + "' is not a directory");
        // access() says yes to root everywhere: a probe file (removed at once) also finds
        // read-only file systems, /proc and /sys.
        int err = ::access(dir.c_str(), W_OK | X_OK) != 0 ? errno : 0;
        if (err == 0) {
          const std::string probe = temporaryPathFor((dir / "probe").string());
          const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
          if (fd < 0) {
            err = errno;
          } else {
            ::close(fd);
            ::unlink(probe.c_str());
          }
        }
        if (err != 0)
          throw OutputPathError(name(o) + ": cannot write in the directory '" + dir.string() + "': " +
                                describeErrno(err));
        break;
      }
      if (errno != ENOENT && errno != ENOTDIR)
        throw OutputPathError(name(o) + ": '" + dir.string() + "': " + describeErrno(errno));
      if (!dir.has_parent_path() || dir.parent_path() == dir) {
        if (dir == ".") break;
        dir = ".";
      } else {
        dir = dir.parent_path();
      }
    }
    for (std::size_t k = 0; k < in_ids.size(); ++k)
      if (id.sameAs(in_ids[k]))
        throw OutputPathError(name(o) + ": is the input file '" + in_names[k] + "', which must not be replaced");
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (id.sameAs(ids[k])) throw OutputPathError(name(o) + ": is the same file as " + name(outputs[k]));
    ids.push_back(id);
  }
}

}  // namespace arcik
