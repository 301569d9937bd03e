// Ctrl-C (SIGINT) and SIGTERM stop a render cleanly: the handler only raises a flag that the
// frame loop polls, so the frames so far can be finalised. A second request ends the process: a
// later signal, or a second Ctrl-C from the terminal. The same signal again from the same process
// within a second (GNU timeout signals its child and then the child's group) is the first one.
#pragma once

#include "cli/exit_code.h"  // kInterruptedExit

namespace flurry::cli {

void catchInterrupts();
bool interrupted();

}  // namespace flurry::cli
