// The batch scripts of a farm plan (farm/plan.h) and the sbatch commands that submit them.
// A clip: bake.sbatch bakes the checkpoints and, when it starts, submits render.sbatch (an
// array of one task a chunk, after the bake succeeded) and encode.sbatch (after every chunk
// succeeded); so one `sbatch OUT/bake.sbatch` submits the chain. A sweep: sweep.sbatch (one
// task a run) and gather.sbatch (after every run succeeded).
#pragma once

#include <string>
#include <vector>

#include "farm/plan.h"

namespace flurry::farm {

struct FarmScript {
  std::string name;  // beside farm.json: "render.sbatch"
  std::string text;
};

std::vector<FarmScript> farmScripts(const FarmPlan& plan);

// `text` as one shell word: 'text', with each ' written '\''.
std::string shellQuote(const std::string& text);

// The one command line that submits the whole plan.
std::string submitCommand(const FarmPlan& plan);
// The command line that submits exactly the array tasks given (chunks or sweep runs) and the
// final job (encode or gather) after them; with no tasks, the final job alone.
std::string resubmitCommand(const FarmPlan& plan, const std::vector<int>& tasks);

}  // namespace flurry::farm
