// Ctrl-C (SIGINT) and SIGTERM stop a render cleanly: the handler only raises a flag that the
// frame loop polls, so the frames so far can be finalised. A second signal ends the process.
#pragma once

#include "cli/exit_code.h"  // kInterruptedExit

namespace flurry::cli {

void catchInterrupts();
bool interrupted();

}  // namespace flurry::cli
