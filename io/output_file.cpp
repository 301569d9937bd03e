#include "io/output_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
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

// "a folder", "a FIFO", ... for a mode that is not a regular file's.
const char* fileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

std::string sizeText(std::uintmax_t bytes) {
  return std::to_string(bytes) + " bytes";
}

// Closes the descriptor when it goes out of scope.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// Opens `path` without blocking and checks that it is a regular file; its size into `size`.
Status openInput(const std::string& path, std::string_view what, Descriptor& in,
                 std::uintmax_t& size) {
  in.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (in.fd < 0)
    return badInput(path + ": cannot read the " + std::string(what) + " (" + std::strerror(errno) +
                    ")");
  struct stat st {};
  if (::fstat(in.fd, &st) != 0)
    return badInput(path + ": cannot read the " + std::string(what) + " (" + std::strerror(errno) +
                    ")");
  if (!S_ISREG(st.st_mode))
    return badInput(path + ": is " + fileKind(st.st_mode) + ", not a " + std::string(what) +
                    "; give the path of a regular file");
  size = std::uintmax_t(st.st_size);
  return {};
}

}  // namespace

Status checkOutputTarget(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return {};  // absent (or unreachable: the write will say)
  if (S_ISREG(st.st_mode)) return {};
  return badInput(path + ": exists and is " + fileKind(st.st_mode) +
                  "; flurry replaces only regular files: give another output path");
}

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
  if (Status ok = checkOutputTarget(target); !ok) {
    discard();
    return ok;
  }
  if (std::rename(temp_.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    discard();
    return ioError(target + ": cannot rename the finished file into place (" + why + ")");
  }
  done_ = true;
  return {};
}

OutputFile::OutputFile(std::string target) : temp_(std::move(target)) {
  if (Status ok = checkOutputTarget(temp_.target()); !ok) {
    error_ = ok.error();
    return;
  }
  file_ = std::fopen(temp_.path().c_str(), "wb");
  if (!file_) error_ = badInput(temp_.target() + ": cannot write (" + std::strerror(errno) + ")");
}

OutputFile::~OutputFile() {
  if (file_) std::fclose(file_);  // the TempPath then removes the temporary
}

Status OutputFile::commit() {
  if (!file_) return error_;
  bool failed = std::ferror(file_) != 0;
  failed = (std::fclose(file_) != 0) || failed;
  file_ = nullptr;
  if (failed) {
    const std::string why = std::strerror(errno);
    temp_.discard();
    return ioError(temp_.target() + ": writing failed (" + why + "; disk full?)");
  }
  return temp_.commit();
}

Status writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  OutputFile out(path);
  if (!out.ok()) return out.error();
  if (!bytes.empty()) std::fwrite(bytes.data(), 1, bytes.size(), out.file());
  return out.commit();
}

Result<std::uintmax_t> inputFileSize(const std::string& path, std::string_view what) {
  Descriptor in;
  std::uintmax_t size = 0;
  if (Status opened = openInput(path, what, in, size); !opened) return opened.error();
  return size;
}

Result<std::vector<unsigned char>> readFile(const std::string& path, std::uintmax_t maxBytes,
                                            std::string_view what, bool prefixOnly) {
  Descriptor in;
  std::uintmax_t size = 0;
  if (Status opened = openInput(path, what, in, size); !opened) return opened.error();
  if (size > maxBytes && !prefixOnly)
    return badInput(path + ": " + sizeText(size) + ", more than any " + std::string(what) +
                    " flurry reads (at most " + sizeText(maxBytes) + ")");
  // Read to the end, but never past the limit: a file that grows while it is read is refused too.
  const std::uintmax_t want = std::min(size, maxBytes);
  std::vector<unsigned char> bytes(std::size_t(want) + 1);
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(in.fd, bytes.data() + got, bytes.size() - got);
    if (n == 0) break;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      return badInput(path + ": cannot read the " + std::string(what) + " (" +
                      std::strerror(errno) + ")");
    got += std::size_t(n);
  }
  if (got > want && !prefixOnly)
    return badInput(path + ": grew while it was read; give a " + std::string(what) +
                    " that no other program is writing");
  bytes.resize(std::min<std::size_t>(got, std::size_t(want)));
  return bytes;
}

Result<std::string> readTextFile(const std::string& path, std::uintmax_t maxBytes,
                                 std::string_view what) {
  Result<std::vector<unsigned char>> bytes = readFile(path, maxBytes, what);
  if (!bytes) return bytes.error();
  return std::string(bytes->begin(), bytes->end());
}

bool writableFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec && !std::filesystem::is_directory(dir)) return false;
  const std::filesystem::path probe =
      std::filesystem::path(dir) / (".flurry-probe-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) return false;
  std::fclose(f);
  std::filesystem::remove(probe, ec);
  return true;
}

}  // namespace flurry::io
