// Outputs are never half-written: write to a temporary name beside the target, rename on commit.
#pragma once

#include <cstdio>
#include <string>

namespace flurry::render {

class OutputFile {
 public:
  // Opens "<target>.tmp-<pid>" for writing; ok() tells whether that worked, error() why not.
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
  std::string target_, temp_, error_;
  std::FILE* file_ = nullptr;
};

}  // namespace flurry::render
