// Ctrl-C (SIGINT) and SIGTERM stop a render cleanly: the handler only raises a flag that the
// frame loop polls, so the frames so far can be finalised. A second signal ends the process.
#pragma once

namespace flurry::cli {

void catchInterrupts();
bool interrupted();
inline constexpr int kInterruptedExit = 130;  // 128 + SIGINT, as shells report it

}  // namespace flurry::cli
