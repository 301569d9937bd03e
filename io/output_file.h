// Outputs are never half-written: every writer writes to a temporary name beside its target and
// renames it onto the target when complete. TempPath is that rule, once; OutputFile is a FILE*
// writer on it, and writeFileAtomically the one-call form. (Writers that open the path
// themselves, FFmpeg's muxer, take a TempPath's path.)
#pragma once

#include <cstdio>
#include <string>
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
  // lands as X.partial.mp4); on failure removes it and says why.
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
  const std::string& error() const { return error_; }
  std::FILE* file() { return file_; }
  // Flushes, closes and renames onto the target. False (with error()) if any write failed.
  bool commit();

 private:
  TempPath temp_;
  std::string error_;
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

// The bytes to path, atomically. BadInput naming the path on failure.
Status writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes);
// The whole file. BadInput naming the path when it cannot be read.
Result<std::vector<unsigned char>> readFile(const std::string& path);

}  // namespace flurry::io
