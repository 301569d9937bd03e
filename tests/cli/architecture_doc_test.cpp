// docs/architecture.md stays true: every folder and file it names exists, and every library
// folder (a CMakeLists.txt with an add_library) is in its table of folders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = FLURRY_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The `code spans` of the page that look like a path in the tree: "sim/", "cli/app.cpp".
std::set<std::string> namedPaths(const std::string& page) {
  std::set<std::string> out;
  const std::regex span("`([a-z_]+/[A-Za-z0-9_./]*)`");
  for (std::sregex_iterator it(page.begin(), page.end(), span), end; it != end; ++it)
    out.insert((*it)[1].str());
  return out;
}

TEST(ArchitectureDoc, EveryFolderAndFileItNamesExists) {
  const std::string page = read(kRoot / "docs/architecture.md");
  ASSERT_FALSE(page.empty());
  const std::set<std::string> paths = namedPaths(page);
  EXPECT_GE(paths.size(), 30u);  // the page names its hops by file
  for (const std::string& p : paths) {
    if (p.rfind("build/", 0) == 0) continue;  // the build tree's, made by CMake
    EXPECT_TRUE(fs::exists(kRoot / p)) << "docs/architecture.md names " << p;
  }
}

TEST(ArchitectureDoc, EveryLibraryFolderIsInItsTable) {
  const std::string page = read(kRoot / "docs/architecture.md");
  int libraries = 0;
  for (const auto& entry : fs::directory_iterator(kRoot)) {
    const fs::path cmake = entry.path() / "CMakeLists.txt";
    if (!entry.is_directory() || !fs::exists(cmake)) continue;
    if (read(cmake).find("add_library(") == std::string::npos) continue;
    ++libraries;
    const std::string row = "| `" + entry.path().filename().string() + "/` |";
    EXPECT_NE(page.find(row), std::string::npos) << "no row for " << entry.path().filename();
  }
  EXPECT_GE(libraries, 9);
}

}  // namespace
