#pragma once
// Output files that are never seen half-written: the contents go to a temporary file in the
// destination's directory, which is flushed to disk and then renamed over the destination
// (rename(2) is atomic within a file system). A reader sees the old file or the new one.

#include <string>

namespace arcik {

// Writes `contents` to `path` atomically, creating missing parent directories. The new file
// gets the usual permissions (0666 minus the umask). Throws arcik::Error naming the path and
// the system's reason (strerror) on any failure; the temporary file is then removed.
// Thread safety: reentrant; concurrent writers of one path each use their own temporary; the last rename wins.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace arcik
