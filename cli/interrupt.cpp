#include "cli/interrupt.h"

#include <csignal>

namespace flurry::cli {
namespace {

volatile std::sig_atomic_t flag = 0;

extern "C" void onInterrupt(int signal) {
  if (flag) {  // the second Ctrl-C: stop now, the default way
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
  flag = 1;
}

}  // namespace

void catchInterrupts() {
  struct sigaction action = {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupted() {
  return flag != 0;
}

}  // namespace flurry::cli
