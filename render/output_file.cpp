#include "render/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace flurry::render {

OutputFile::OutputFile(std::string target)
    : target_(std::move(target)), temp_(target_ + ".tmp-" + std::to_string(getpid())) {
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) error_ = target_ + ": cannot write (" + std::strerror(errno) + ")";
}

OutputFile::~OutputFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(temp_.c_str());
  }
}

bool OutputFile::commit() {
  if (!file_) return false;
  bool failed = std::ferror(file_) != 0;
  failed = (std::fclose(file_) != 0) || failed;
  file_ = nullptr;
  if (failed) {
    error_ = target_ + ": writing failed (" + std::strerror(errno) + "; disk full?)";
    std::remove(temp_.c_str());
    return false;
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    error_ =
        target_ + ": cannot rename the finished file into place (" + std::strerror(errno) + ")";
    std::remove(temp_.c_str());
    return false;
  }
  return true;
}

}  // namespace flurry::render
