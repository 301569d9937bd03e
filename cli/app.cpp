#include "cli/app.h"

#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "base/suggest.h"
#include "cli/commands.h"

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

// The arguments CLI11 could not place: unknown options by name, with the nearest valid one.
// Other words are told only when no option was unknown: after "--qualty draft" the scene file
// is left over only because "draft" took its place.
void reportExtras(const CLI::App& app) {
  const CLI::App* command = &app;
  for (const CLI::App* sub : app.get_subcommands()) command = sub;
  const std::string prefix = "flurry " + command->get_name() + ": ";
  const std::vector<std::string> names = optionNames(*command);
  bool unknownOption = false;
  for (const std::string& arg : command->remaining()) {
    if (arg.size() < 2 || arg[0] != '-') continue;
    const std::string name = arg.substr(0, arg.find('='));
    std::cerr << prefix << "unknown option '" << name << "'" << didYouMean(name, names) << "\n";
    unknownOption = true;
  }
  if (unknownOption) return;
  for (const std::string& arg : command->remaining())
    std::cerr << prefix << "unexpected argument '" << arg << "'\n";
}

}  // namespace

void addCommands(CLI::App& app, int* exitCode) {
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  addSimCommand(app, exitCode);
  addRenderCommand(app, exitCode);
  addEncodeCommand(app, exitCode);
  addCompareCommand(app, exitCode);
  addBenchCommand(app, exitCode);
  addRegressCommand(app, exitCode);
  addBakeCommand(app, exitCode);
  addFarmCommand(app, exitCode);
}

int parseAndRun(CLI::App& app, int argc, const char* const* argv, const int* exitCode) {
  if (unknownCommand(app, argc, argv)) return kBadInput;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError&) {
    reportExtras(app);
    std::cerr << "Run with --help for the options.\n";
    return kBadInput;
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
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
