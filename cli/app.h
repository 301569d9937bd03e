// The flurry command line: its subcommands and how a parse error is told to the user.
#pragma once

#include <CLI/CLI.hpp>

namespace flurry::cli {

// Registers every subcommand on app; the chosen one's callback stores its exit code in *exitCode.
void addCommands(CLI::App& app, int* exitCode);

// Parses argv, which runs the chosen subcommand's callback, and returns the exit code: the
// command's (*exitCode after the parse), 0 for --help, 2 for a command line that does not parse.
// A mistyped command or option is told with the nearest valid name.
int parseAndRun(CLI::App& app, int argc, const char* const* argv, const int* exitCode);

}  // namespace flurry::cli
