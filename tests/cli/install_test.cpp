// `cmake --install build --prefix P` gives a working flurry: the binary renders a frame from a
// folder with no source tree (the shaders are compiled in), and the prefix holds the docs, the
// man page made from the command's --help-all, and bash completion read from its help.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

std::string fileText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class Install : public test::TempDirTest {};

TEST_F(Install, APrefixHoldsAWorkingFlurryItsManPageCompletionAndDocs) {
  const fs::path prefix = dir_ / "prefix";
  auto installed = test::runShell("cmake --install " + std::string(FLURRY_BUILD_DIR) +
                                  " --prefix " + prefix.string() + " 2>&1");
  ASSERT_EQ(installed.status, 0) << installed.output;

  // A frame rendered by the installed binary, from a folder away from the source tree.
  const fs::path work = dir_ / "work";
  fs::create_directories(work);
  std::ofstream(work / "dot.toml") << "dimension = 2\n[[particle]]\nposition = [0, 0]\n"
                                      "[render]\nwidth = 32\nheight = 32\n";
  const std::string bin = (prefix / "bin").string();
  auto rendered = test::runShell("cd " + work.string() + " && " + bin +
                                 "/flurry render dot.toml --at 0 -q -o dot.png 2>&1");
  EXPECT_EQ(rendered.status, 0) << rendered.output;
  EXPECT_GT(fs::exists(work / "dot.png") ? fs::file_size(work / "dot.png") : 0, 0u);

  // The man page is the help: every command's options, the binary's path replaced by its name.
  const std::string man = fileText(prefix / "share/man/man1/flurry.1");
  EXPECT_EQ(man.rfind(".TH FLURRY 1", 0), 0u) << man.substr(0, 200);
  for (const char* text : {"--transparent", "--compare", "--strict", "--thorough", "Usage: flurry"})
    EXPECT_NE(man.find(text), std::string::npos) << text;
  EXPECT_EQ(man.find(FLURRY_BUILD_DIR), std::string::npos);

  // Completion of a command and of an option, with the installed flurry on PATH.
  const fs::path completion = prefix / "share/bash-completion/completions/flurry";
  auto complete = [&](const std::string& words, int word) {
    return test::runShell("PATH=" + bin + ":$PATH bash -c 'source " + completion.string() +
                          "; COMP_WORDS=(" + words + "); COMP_CWORD=" + std::to_string(word) +
                          "; _flurry; echo \"${COMPREPLY[*]}\"' 2>&1");
  };
  EXPECT_EQ(complete("flurry ren", 1).output, "render\n");
  EXPECT_EQ(complete("flurry render --transp", 2).output, "--transparent\n");
  EXPECT_EQ(complete("flurry bench cloth --thor", 3).output, "--thorough\n");

  EXPECT_TRUE(fs::exists(prefix / "share/doc/flurry/README.md"));
  EXPECT_TRUE(fs::exists(prefix / "share/doc/flurry/commands.md"));
}

}  // namespace
}  // namespace flurry::cli
