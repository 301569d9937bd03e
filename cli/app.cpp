#include "cli/app.h"

#include <iostream>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "base/suggest.h"
#include "cli/commands.h"
#include "cli/version.h"

namespace flurry::cli {
namespace {

std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// argv[1] names no command: CLI11 would say only "A subcommand is required".
bool unknownCommand(const CLI::App& app, int argc, const char* const* argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::vector<std::string> names = commandNames(app);
  const std::string typed = argv[1];
  for (const auto& n : names)
    if (n == typed) return false;
  std::cerr << "flurry: unknown command '" << typed << "'" << didYouMean(typed, names)
            << "; commands: " << joined(names) << "\n";
  return true;
}

std::vector<std::string> optionNames(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* o : command.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// The deepest command parsed ("bench cloth"), and its words after "flurry".
const CLI::App* parsedCommand(const CLI::App& app, std::string& words) {
  const CLI::App* command = &app;
  for (;;) {
    const std::vector<CLI::App*> subs = command->get_subcommands();
    if (subs.empty()) return command;
    command = subs.back();
    words += (words.empty() ? "" : " ") + command->get_name();
  }
}

std::string prefixOf(const std::string& words) {
  return "flurry" + (words.empty() ? std::string() : " " + words) + ": ";
}

std::string helpHint(const std::string& words) {
  return "; see `flurry " + (words.empty() ? std::string("help") : words + " --help") + "`";
}

// The arguments CLI11 could not place: unknown options by name, with the nearest valid one.
// Other words are told only when no option was unknown: after "--qualty draft" the scene file
// is left over only because "draft" took its place.
void reportExtras(const CLI::App& app) {
  std::string words;
  const CLI::App* command = parsedCommand(app, words);
  const std::string prefix = prefixOf(words), hint = helpHint(words);
  const std::vector<std::string> names = optionNames(*command);
  bool unknownOption = false;
  for (const std::string& arg : command->remaining()) {
    if (arg.size() < 2 || arg[0] != '-') continue;
    const std::string name = arg.substr(0, arg.find('='));
    std::cerr << prefix << "unknown option '" << name << "'" << didYouMean(name, names) << hint
              << "\n";
    unknownOption = true;
  }
  if (unknownOption) return;
  for (const std::string& arg : command->remaining())
    std::cerr << prefix << "unexpected argument '" << arg << "'" << hint << "\n";
}

// Every other parse error in the commands' one format, "flurry CMD: what; see ...": CLI11's
// own was "what" alone, then "Run with --help for more information.". A missing subcommand
// lists the ones there are.
void reportParseError(const CLI::App& app, const CLI::ParseError& e) {
  std::string words;
  const CLI::App* command = parsedCommand(app, words);
  std::string what = e.what();
  if (what == "A subcommand is required")
    what = std::string(words.empty() ? "a command" : "a subcommand") +
           " is required: " + joined(commandNames(*command));
  std::cerr << prefixOf(words) << what << helpHint(words) << "\n";
}

// `flurry help [CMD [SUB]]`: the help of `flurry CMD SUB --help`, or the list of commands.
int printHelp(const CLI::App& app, const std::vector<std::string>& words) {
  const CLI::App* command = &app;
  std::string path = app.get_name();  // as --help's usage line says it: argv[0] and the words
  for (const std::string& word : words) {
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : command->get_subcommands([](const CLI::App*) { return true; }))
      if (s->get_name() == word) sub = s;
    if (!sub) {
      const std::vector<std::string> names = commandNames(*command);
      std::cerr << "flurry help: no command '" << word << "'" << didYouMean(word, names)
                << "; commands: " << joined(names) << "\n";
      return kBadInput;
    }
    command = sub;
    path += " " + word;
  }
  // Not App::help(), which gives the help of the command parsed (this one, `help`).
  std::cout << command->get_formatter()->make_help(command, path, CLI::AppFormatMode::Normal);
  return kOk;
}

void addHelpCommand(CLI::App& app, int* exitCode) {
  auto words = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("help",
                                     "Help for a command: `flurry help render` is "
                                     "`flurry render --help`");
  cmd->add_option("command", *words, "The command (and subcommand: bench cloth)");
  cmd->callback([&app, words, exitCode] { *exitCode = printHelp(app, *words); });
}

// Two or three command lines a command's help ends with, one table for all of them so that a
// test holds every command to it (a footer set in each command's file would be easy to forget).
struct Examples {
  const char* command;  // words after "flurry"
  const char* lines;
};
constexpr Examples kExamples[] = {
    {"sim",
     "flurry sim scenes/seed_projectile.toml --until 2 --dump out/projectile.csv\n"
     "  flurry sim scenes/seed_spring_pair.toml --method rk4 --dt 0.01 --save-state out/pair.state\n"},
    {"render",
     "flurry render scenes/snow.toml --quality draft -o out/snow.mp4\n"
     "  flurry render scenes/snow.toml --at 5 --width 640 --height 360 -o out/snow.png\n"
     "  flurry render scenes/course/orbit.toml --compare euler,rk4 --sheet 4x2 -o out/orbit.png\n"},
    {"encode",
     "flurry encode out/frames -o out/clip.mp4 --fps 30\n"
     "  flurry encode 'out/frames/frame_%05d.png' -o out/clip.webm --quality final\n"},
    {"compare",
     "flurry compare out/a.png out/b.png\n"
     "  flurry compare out/a.png out/b.png --diff out/diff.png --fail 0.05 --json\n"},
    {"bench",
     "flurry bench accuracy scenes/oscillator.toml -o out/bench\n"
     "  flurry bench stability scenes/seed_spring_pair.toml\n"
     "  flurry bench cloth --sizes 16\n"},
    {"bench accuracy",
     "flurry bench accuracy scenes/oscillator.toml -o out/bench\n"
     "  flurry bench accuracy scenes/oscillator.toml --methods euler,rk4 --dts 0.01,0.005\n"},
    {"bench stability",
     "flurry bench stability scenes/seed_spring_pair.toml\n"
     "  flurry bench stability scenes/cloth_small.toml --methods verlet,rk4 --no-plot\n"},
    {"bench cloth",
     "flurry bench cloth\n"
     "  flurry bench cloth --sizes 24,48 --until 0.5 -o out/cloth-bench\n"
     "  flurry bench cloth --thorough   (sizes 64 and 128: past 30 minutes)\n"},
    {"regress",
     "flurry regress tests/render/goldens.toml\n"
     "  flurry regress tests/render/goldens.toml --filter 'snow*' --update\n"},
    {"bake",
     "flurry bake scenes/snow.toml --every 2 -o out/snow-bake\n"
     "  flurry render scenes/snow.toml --from out/snow-bake --frame-range 0:60 --frames out/f\n"},
    {"farm",
     "flurry farm slurm scenes/snow.toml --chunks 8 -o /shared/snow\n"
     "  flurry farm status /shared/snow\n"},
    {"farm slurm",
     "flurry farm slurm scenes/snow.toml --chunks 8 -o /shared/snow\n"
     "  flurry farm slurm --sweep sweep.toml -o /shared/sweep --throttle 20\n"},
    {"farm status", "flurry farm status /shared/snow\n"},
    {"farm gather", "flurry farm gather /shared/sweep\n"},
    {"help", "flurry help render\n  flurry help bench cloth\n"},
};

CLI::App* commandAt(CLI::App& app, const std::string& words) {
  CLI::App* command = &app;
  std::string word;
  for (std::istringstream in(words); in >> word;) command = command->get_subcommand(word);
  return command;
}

void addExamples(CLI::App& app) {
  for (const Examples& e : kExamples)
    commandAt(app, e.command)->footer(std::string("Examples:\n  ") + e.lines);
}

}  // namespace

void addCommands(CLI::App& app, int* exitCode) {
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  // A function: the GL context and the x264 probe are made only when --version is asked for.
  app.set_version_flag(
      "--version", [] { return versionText(); },
      "flurry's version and commit, the GL renderer, FFmpeg and x264");
  addSimCommand(app, exitCode);
  addRenderCommand(app, exitCode);
  addEncodeCommand(app, exitCode);
  addCompareCommand(app, exitCode);
  addBenchCommand(app, exitCode);
  addRegressCommand(app, exitCode);
  addBakeCommand(app, exitCode);
  addFarmCommand(app, exitCode);
  addHelpCommand(app, exitCode);
  addExamples(app);
}

int parseAndRun(CLI::App& app, int argc, const char* const* argv, const int* exitCode) {
  if (unknownCommand(app, argc, argv)) return kBadInput;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError&) {
    reportExtras(app);
    return kBadInput;
  } catch (const CLI::ParseError& e) {
    reportParseError(app, e);
    return kBadInput;
  } catch (const std::bad_alloc&) {
    // The estimate (--max-memory) passed, but an allocation failed: say so, never abort. The
    // temporaries go with the unwinding.
    std::cerr << "flurry: out of memory (an allocation failed although the scene's estimate "
                 "fitted); give a smaller scene or size, or a lower --max-memory to be told "
                 "before a run starts\n";
    return kBadInput;
  }
  return *exitCode;
}

}  // namespace flurry::cli
