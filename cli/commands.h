// Subcommands of the flurry binary. Each returns the process exit code (cli/exit_code.h).
#pragma once

#include <CLI/CLI.hpp>

#include "cli/exit_code.h"

namespace flurry::cli {

// Registers `flurry sim` on app; the callback stores its exit code in *exitCode.
void addSimCommand(CLI::App& app, int* exitCode);
void addRenderCommand(CLI::App& app, int* exitCode);
void addBakeCommand(CLI::App& app, int* exitCode);
void addEncodeCommand(CLI::App& app, int* exitCode);
void addCompareCommand(CLI::App& app, int* exitCode);
void addBenchCommand(CLI::App& app, int* exitCode);
void addRegressCommand(CLI::App& app, int* exitCode);
void addFarmCommand(CLI::App& app, int* exitCode);

}  // namespace flurry::cli
