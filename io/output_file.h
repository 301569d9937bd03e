// Outputs are never half-written: every writer writes to a temporary name beside its target and
// renames it onto the target when complete. TempPath is that rule, once; OutputFile is a FILE*
// writer on it, and writeFileAtomically the one-call form. (Writers that open the path
// themselves, FFmpeg's muxer, take a TempPath's path.)
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"

namespace flurry::io {

class TempPath {
 public:
  // "<target>.tmp-<pid>.<host>": beside the target, so the rename stays on one file system. The
  // first TempPath in a folder clears that folder's stale temporaries (removeStaleTemporaries).
  explicit TempPath(std::string target);
  ~TempPath();  // removes the temporary unless committed
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;

  const std::string& target() const { return target_; }
  const std::string& path() const { return temp_; }
  // Renames the temporary onto the target (or onto another name beside it: an interrupted clip
  // lands as X.partial.mp4); on failure removes it and says why (BadInput when the target is not
  // a regular file, Io when the rename itself fails).
  Status commit() { return commitAs(target_); }
  Status commitAs(const std::string& target);
  // Removes the temporary now (a failed write).
  void discard();

 private:
  std::string target_, temp_;
  bool done_ = false;
};

class OutputFile {
 public:
  // Opens the temporary for writing; ok() tells whether that worked, error() why not.
  explicit OutputFile(std::string target);
  ~OutputFile();  // removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  bool ok() const { return file_ != nullptr; }
  // Why it could not be opened (BadInput: the path is not writable or not a regular file).
  const Error& error() const { return error_; }
  std::FILE* file() { return file_; }
  // Flushes, closes and renames onto the target. An Io error if a write failed (a full disk, a
  // file size limit), and the temporary is gone.
  Status commit();

 private:
  TempPath temp_;
  Error error_;
  std::FILE* file_ = nullptr;
};

// "<target><mark><pid>.<host>" (mark ".tmp-" or ".spool-"): whose process on which machine
// writes it, so that nodes of a render farm writing into one shared folder never take each
// other's files for stale.
std::string temporaryName(const std::string& target, const char* mark);

// Removes the temporaries that a killed flurry left in `folder`: "<name>.tmp-<pid>.<host>" and
// "<name>.spool-<pid>.<host>" (the GIF's frame spool; also the older names without ".<host>")
// of this machine whose process no longer exists. A process that is alive, or that cannot be
// asked (another user's), keeps its files; so do other machines'. Returns how many went.
int removeStaleTemporaries(const std::string& folder);

// An output may replace a regular file, never anything else: a folder, a device (as root,
// renaming over /dev/null would replace it), a FIFO, a socket, or a symbolic link (which a
// rename would replace by a file rather than write through). OK when `path` does not exist or
// is a regular file; BadInput saying what it is otherwise. OutputFile and TempPath::commit check
// it again, so a target that changed meanwhile is still never replaced.
Status checkOutputTarget(const std::string& path);

// The folder exists (created if need be) and accepts a new file: false if it cannot be made or
// written into (a probe file is created and removed). The caller's message says what was to go
// there.
bool writableFolder(const std::string& dir);

// The bytes to path, atomically. BadInput naming the path when it cannot be opened, Io when a
// write fails.
Status writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes);

// Inputs are checked before they are read: a regular file (a FIFO would block the read until a
// writer comes, a device or /proc file may never end) of at most `maxBytes`. `what` names the
// input in messages ("scene file", "checkpoint"). The open never blocks (O_NONBLOCK), and the
// type is taken from the opened file (fstat), so a path swapped after the check is no danger.
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t(1) << 30;  // 1 GiB
// The file's size, after the type check.
Result<std::uintmax_t> inputFileSize(const std::string& path, std::string_view what = "input file");
// The whole file, or its first `maxBytes` bytes when `prefixOnly` (a header read before deciding
// whether the rest is worth reading). BadInput naming the path when it cannot be read, is not a
// regular file, or is larger than maxBytes (unless prefixOnly).
Result<std::vector<unsigned char>> readFile(const std::string& path,
                                            std::uintmax_t maxBytes = kMaxInputBytes,
                                            std::string_view what = "input file",
                                            bool prefixOnly = false);
// The file as text, with the same checks.
Result<std::string> readTextFile(const std::string& path, std::uintmax_t maxBytes,
                                 std::string_view what);

}  // namespace flurry::io
