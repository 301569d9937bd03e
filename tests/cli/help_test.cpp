// What a new user types first: --version, `flurry help CMD`, each command's help ending with
// examples, and one name for the output option on every command.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "base/plural.h"
#include "cli/app.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every command and subcommand, by its words after "flurry" ("bench cloth"), as the binary
// registers them.
struct Command {
  std::string words;
  CLI::App* app;
};

void collect(CLI::App* app, const std::string& words, std::vector<Command>& out) {
  for (CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; })) {
    const std::string name = words.empty() ? sub->get_name() : words + " " + sub->get_name();
    out.push_back({name, sub});
    collect(sub, name, out);
  }
}

class Commands : public testing::Test {
 protected:
  void SetUp() override {
    flurry::cli::addCommands(app_, &exitCode_);
    collect(&app_, "", commands_);
  }
  CLI::App app_{"flurry"};
  int exitCode_ = 0;
  std::vector<Command> commands_;
};

// It said "A subcommand is required". The commit is the build's (12 hex digits), or "unknown"
// outside a git checkout; x264's build is read from the SEI of one encoded frame.
TEST(Version, NamesTheVersionCommitRendererFfmpegAndX264) {
  auto r = runFlurry("--version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::regex_search(
      r.output, std::regex(R"(^flurry \d+\.\d+\.\d+ \(git ([0-9a-f]{12}|unknown)\)\n)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\nGL: .+, OpenGL \d)"))) << r.output;
  EXPECT_TRUE(
      std::regex_search(r.output, std::regex(R"(\nFFmpeg \S+, libavcodec \d+\.\d+\.\d+\n)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\nx264: core \d+)"))) << r.output;
  EXPECT_FALSE(has(r.output, "required")) << r.output;
}

// The commit is the checkout's HEAD when the source is a git checkout (CMake reads it at
// configure time and configures again when HEAD moves).
TEST(Version, TheCommitIsTheCheckoutsHead) {
  auto head = flurry::test::runShell("git -C " + std::string(FLURRY_SOURCE_DIR) +
                                     " rev-parse --short=12 HEAD 2>/dev/null");
  if (head.status != 0 || head.output.size() < 12) GTEST_SKIP() << "not a git checkout";
  auto r = runFlurry("--version");
  EXPECT_TRUE(has(r.output, "(git " + head.output.substr(0, 12) + ")")) << r.output;
}

TEST(Help, HelpCommandIsTheCommandsHelp) {
  for (const std::string command : {"render", "bench cloth", "farm slurm", "sim"}) {
    auto viaHelp = runFlurry("help " + command);
    auto viaFlag = runFlurry(command + " --help");
    EXPECT_EQ(viaHelp.status, 0) << command << ": " << viaHelp.output;
    EXPECT_EQ(viaHelp.output, viaFlag.output) << command;
  }
}

TEST(Help, HelpAloneListsTheCommands) {
  auto r = runFlurry("help");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, runFlurry("--help").output);
  for (const std::string command : {"sim", "render", "encode", "bench", "regress", "farm"})
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\n  " + command + " +\\S"))) << command;
}

// `./flurry course` and `./flurry stills` are the wrapper's, not the binary's: the wrapper's
// help lists them after the binary's (the build is up to date here: no work for ninja).
TEST(Help, TheWrappersHelpListsItsOwnCommands) {
  const fs::path build = fs::path(FLURRY_BINARY).parent_path().parent_path();
  auto r = flurry::test::runShell("FLURRY_BUILD_DIR=" + build.string() + " " +
                                  std::string(FLURRY_SOURCE_DIR) + "/flurry --help 2>&1");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, runFlurry("--help").output)) << r.output;
  for (const std::string command : {"test", "test-sanitized", "fuzz", "stills", "course"})
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\n  " + command + " "))) << command;
}

TEST(Help, HelpOfAnUnknownCommandGetsTheNearestOne) {
  auto r = runFlurry("help rendr");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "flurry help: no command 'rendr' (did you mean 'render'?)"))
      << r.output;
}

// Two or three examples (one where the command takes nothing but a folder), each a command
// line of that very command.
TEST_F(Commands, EveryHelpEndsWithExamplesOfItsCommand) {
  ASSERT_GE(commands_.size(), 15u);
  for (const Command& c : commands_) {
    const std::string help = c.app->help();
    const std::size_t at = help.find("\nExamples:\n");
    ASSERT_NE(at, std::string::npos) << c.words << ":\n" << help;
    const std::string tail = help.substr(at);
    int lines = 0;
    for (std::size_t k = tail.find("\n  flurry "); k != std::string::npos;
         k = tail.find("\n  flurry ", k + 1))
      ++lines;
    EXPECT_GE(lines, 1) << c.words;
    EXPECT_LE(lines, 3) << c.words;
    EXPECT_TRUE(has(tail, "\n  flurry " + c.words + " ")) << c.words << tail;
  }
}

// -o was --output on render, encode and bake but --out on bench and farm: --output everywhere,
// --out kept where it was.
TEST_F(Commands, TheOutputOptionIsOutputEverywhere) {
  int withO = 0;
  for (const Command& c : commands_) {
    const CLI::Option* o = nullptr;
    for (const CLI::Option* opt : c.app->get_options())
      for (const auto& s : opt->get_snames())
        if (s == "o") o = opt;
    if (!o) continue;
    ++withO;
    const std::vector<std::string> names = o->get_lnames();
    EXPECT_EQ(names.front(), "output") << c.words;
    const bool hadOut = c.words.starts_with("bench ") || c.words == "farm slurm";
    EXPECT_EQ(std::find(names.begin(), names.end(), "out") != names.end(), hadOut) << c.words;
  }
  EXPECT_EQ(withO, 7);  // render, encode, bake, bench accuracy|stability|cloth, farm slurm
}

// The help said "bisection to 1%" while the code bisected to 0.1% (study::kStabilityBisection).
TEST(Help, BenchStabilitySaysItsBisection) {
  auto r = runFlurry("bench stability --help");
  EXPECT_TRUE(has(r.output, "bisection to 0.1%")) << r.output;
}

TEST(Plural, OneHasTheSingular) {
  EXPECT_EQ(flurry::counted(1, "frame"), "1 frame");
  EXPECT_EQ(flurry::counted(0, "frame"), "0 frames");
  EXPECT_EQ(flurry::counted(2, "particle"), "2 particles");
}

class OutputOption : public flurry::test::TempDirTest {};

// --output on farm slurm writes where --out wrote.
TEST_F(OutputOption, FarmSlurmTakesOutputAndOut) {
  const std::string scene = std::string(FLURRY_SOURCE_DIR) + "/scenes/seed_projectile.toml";
  for (const std::string name : {"--output", "--out"}) {
    const fs::path out = dir_ / name.substr(2);
    auto r = runFlurry("farm slurm " + scene + " --chunks 2 " + name + " " + out.string());
    EXPECT_EQ(r.status, 0) << name << ": " << r.output;
    EXPECT_TRUE(fs::exists(out / "farm.json")) << name << ": " << r.output;
  }
}

}  // namespace
