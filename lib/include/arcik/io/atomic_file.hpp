#pragma once
// Output files that are never seen half-written: the contents go to a temporary file in the
// destination's directory, which is flushed to disk and then renamed over the destination
// (rename(2) is atomic within a file system). A reader sees the old file or the new one.
//
// Temporaries are named `.<name>.tmp.<pid>@<host>.<thread>.<clock>.<attempt>` beside `<name>`.
// A process killed with SIGKILL cannot remove its own; removeStaleTemporaries() removes those of
// processes no longer alive on this host, and every writer below calls it for its destination.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "arcik/errors.hpp"

namespace arcik {

// An output path that must not be written (checkOutputs): programs treat it as bad input.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
class OutputPathError : public Error {
 public:
  using Error::Error;
};

// Writes `contents` to `path` atomically, creating missing parent directories. The new file
// gets the usual permissions (0666 minus the umask). Throws arcik::Error naming the path and
// the system's reason (strerror) on any failure; the temporary file is then removed.
// Thread safety: reentrant; concurrent writers of one path each use their own temporary; the last rename wins.
void writeFileAtomically(const std::string& path, const std::string& contents);

// The same, streamed: append() chunks as they are made, commit() to publish the file. Until
// commit() nothing is visible at `path`; destroying an uncommitted writer (an exception, an
// early return) removes the temporary and leaves `path` as it was.
// Thread safety: one object belongs to one thread; distinct objects are independent.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);  // creates the parents and the temporary; throws Error
  ~AtomicFileWriter();                          // abandons the temporary unless committed
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void append(std::string_view chunk);  // buffered; throws Error (and abandons) on a write failure
  void commit();                        // flush, fsync, close, rename; throws Error (and abandons)
  const std::string& path() const noexcept { return path_; }
  const std::string& temporaryPath() const noexcept { return tmp_; }
  std::size_t bytesWritten() const noexcept { return written_ + buffer_.size(); }

 private:
  void flushBuffer();
  void writeAll(const char* data, std::size_t size);  // to the temporary, retrying short writes
  [[noreturn]] void abandon(const char* what, int err);

  std::string path_, tmp_, buffer_;
  int fd_ = -1;
  std::size_t written_ = 0;
};

// A temporary-file name beside `path` in the pattern above, not yet created (for a file that
// another program writes, e.g. a figure, and this one renames). `extension` is appended (".png").
std::string temporaryPathFor(const std::string& path, const std::string& extension = "");

// Removes the temporaries of `path` (the pattern above) whose process is no longer alive on this
// host, as regular files owned by this user. Names without `@<host>` (written by earlier
// versions) count as this host's. Returns how many were removed; never throws.
// Thread safety: reentrant; this process's own temporaries are never removed.
std::size_t removeStaleTemporaries(const std::string& path);

// The files a command reads and the ones it will write, checked before any work (checkOutputs).
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct OutputSpec {
  std::string path;
  std::string label;  // how the user named it: "--out", "--figure", "--out-dir file results.json"
};

// Refuses, with OutputPathError naming the label, the path and the reason, any output that
//  - is empty, a directory, a device node, a FIFO, a socket or a symbolic link (never written
//    through: rename would replace the link, and /dev/stdout is one),
//  - is the same file as one of `inputs` (compared by device and inode, so hard links and other
//    spellings count) or as another output (by inode, else by normalised absolute path),
//  - lies under a path component that is not a directory, or in a directory this process may
//    not write (or create): besides access(2), a probe file is created there and removed at
//    once (root passes access() even on read-only file systems).
// Nothing else is created or changed. Thread safety: reentrant.
void checkOutputs(const std::vector<OutputSpec>& outputs, const std::vector<std::string>& inputs);

}  // namespace arcik
