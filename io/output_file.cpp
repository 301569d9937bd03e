#include "io/output_file.h"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

namespace flurry::io {

namespace {

// This machine's name as a temporary carries it: the short host name, letters, digits and '-'.
const std::string& hostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return std::string("localhost");
    std::string t;
    for (const char* c = name; *c && *c != '.'; ++c)
      t += std::isalnum(static_cast<unsigned char>(*c)) || *c == '-' ? *c : '-';
    return t.empty() ? std::string("localhost") : t;
  }();
  return tag;
}

// The pid in "<name>.tmp-<pid>.<host>" or "<name>.spool-<pid>.<host>" (or without ".<host>",
// as flurry named them before) when the host is this one; 0 otherwise. A pid on another machine
// (folders shared by a render farm's nodes) says nothing about processes here: such files are
// never taken for stale.
long temporaryOwner(const std::string& name) {
  for (const char* mark : {".tmp-", ".spool-"}) {
    const std::size_t at = name.rfind(mark);
    if (at == std::string::npos || at == 0) continue;
    const std::string rest = name.substr(at + std::strlen(mark));
    const std::size_t dot = rest.find('.');
    const std::string digits = rest.substr(0, dot);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    if (dot != std::string::npos && rest.substr(dot + 1) != hostTag()) return 0;
    return std::stol(digits);
  }
  return 0;
}

// Each folder is swept once a process: a render writes thousands of frames into one.
void sweepOnce(const std::string& target) {
  static std::mutex mutex;
  static std::set<std::string> swept;
  const std::filesystem::path parent = std::filesystem::path(target).parent_path();
  const std::string folder = parent.empty() ? std::string(1, '.') : parent.string();
  const std::lock_guard<std::mutex> lock(mutex);
  if (swept.insert(folder).second) removeStaleTemporaries(folder);
}

}  // namespace

std::string temporaryName(const std::string& target, const char* mark) {
  return target + mark + std::to_string(getpid()) + "." + hostTag();
}

int removeStaleTemporaries(const std::string& folder) {
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const long pid = temporaryOwner(entry.path().filename().string());
    // kill(pid, 0) fails with ESRCH only when no such process exists.
    if (pid <= 0 || pid == long(getpid()) || ::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code removeError;
    if (entry.is_regular_file(removeError) && std::filesystem::remove(entry.path(), removeError))
      ++removed;
  }
  return removed;
}

TempPath::TempPath(std::string target)
    : target_(std::move(target)), temp_(temporaryName(target_, ".tmp-")) {
  sweepOnce(target_);
}

TempPath::~TempPath() {
  discard();
}

void TempPath::discard() {
  if (done_) return;
  std::remove(temp_.c_str());
  done_ = true;
}

Status TempPath::commitAs(const std::string& target) {
  if (done_) return badInput(target + ": nothing to rename into place");
  if (std::rename(temp_.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    discard();
    return badInput(target + ": cannot rename the finished file into place (" + why + ")");
  }
  done_ = true;
  return {};
}

OutputFile::OutputFile(std::string target) : temp_(std::move(target)) {
  file_ = std::fopen(temp_.path().c_str(), "wb");
  if (!file_) error_ = temp_.target() + ": cannot write (" + std::strerror(errno) + ")";
}

OutputFile::~OutputFile() {
  if (file_) std::fclose(file_);  // the TempPath then removes the temporary
}

bool OutputFile::commit() {
  if (!file_) return false;
  bool failed = std::ferror(file_) != 0;
  failed = (std::fclose(file_) != 0) || failed;
  file_ = nullptr;
  if (failed) {
    error_ = temp_.target() + ": writing failed (" + std::strerror(errno) + "; disk full?)";
    temp_.discard();
    return false;
  }
  if (Status renamed = temp_.commit(); !renamed) {
    error_ = renamed.error().message;
    return false;
  }
  return true;
}

Status writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  OutputFile out(path);
  if (!out.ok()) return badInput(out.error());
  if (!bytes.empty()) std::fwrite(bytes.data(), 1, bytes.size(), out.file());
  if (!out.commit()) return badInput(out.error());
  return {};
}

Result<std::vector<unsigned char>> readFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return badInput(path + ": cannot read (" + std::strerror(errno) + ")");
  std::vector<unsigned char> bytes;
  unsigned char buffer[1 << 16];
  std::size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0)
    bytes.insert(bytes.end(), buffer, buffer + got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return badInput(path + ": cannot read (a read error; is it a folder?)");
  return bytes;
}

}  // namespace flurry::io
