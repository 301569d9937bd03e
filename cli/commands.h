// Subcommands of the flurry binary. Each returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>

namespace flurry::cli {

// 1: the machine cannot do it (no GL context); 2: bad input; 3: numerical blow-up; 130:
// interrupted (cli/interrupt.h).
enum ExitCode { kOk = 0, kNoGl = 1, kBadInput = 2, kBlowUp = 3 };

// Registers `flurry sim` on app; the callback stores its exit code in *exitCode.
void addSimCommand(CLI::App& app, int* exitCode);
void addRenderCommand(CLI::App& app, int* exitCode);
void addEncodeCommand(CLI::App& app, int* exitCode);
void addCompareCommand(CLI::App& app, int* exitCode);
void addBenchCommand(CLI::App& app, int* exitCode);

}  // namespace flurry::cli
