#include "cli/interrupt.h"

#include <time.h>

#include <csignal>

namespace flurry::cli {
namespace {

volatile std::sig_atomic_t flag = 0;
// The first signal's number, sender and time, for telling a repeat from a second request.
volatile std::sig_atomic_t firstSignal = 0;
volatile pid_t firstSender = 0;
volatile bool firstFromProcess = false;
timespec firstAt{};

// A repeat of the first signal by the same process within this window is the same request:
// GNU `timeout` (without --foreground) sends SIGTERM to its child and then again to the whole
// process group, microseconds apart, and `kill -- -PGID` from a script reaches us as well as our
// parent's group. A human's second Ctrl-C comes from the terminal (si_code SI_KERNEL), never
// from a process, and always counts.
constexpr double kRepeatWindowSeconds = 1.0;

double secondsSince(const timespec& then) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe (POSIX)
  return double(now.tv_sec - then.tv_sec) + 1e-9 * double(now.tv_nsec - then.tv_nsec);
}

bool fromProcess(const siginfo_t* info) {
  return info && (info->si_code == SI_USER || info->si_code == SI_QUEUE);
}

extern "C" void onInterrupt(int signal, siginfo_t* info, void*) {
  if (flag) {
    const bool repeat = signal == firstSignal && fromProcess(info) && firstFromProcess &&
                        info->si_pid == firstSender && secondsSince(firstAt) < kRepeatWindowSeconds;
    if (repeat) return;
    // A second request: stop now, the default way.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  firstSignal = signal;
  firstFromProcess = fromProcess(info);
  firstSender = firstFromProcess ? info->si_pid : 0;
  clock_gettime(CLOCK_MONOTONIC, &firstAt);
  flag = 1;
}

}  // namespace

void catchInterrupts() {
  struct sigaction action = {};
  action.sa_sigaction = onInterrupt;
  action.sa_flags = SA_SIGINFO;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupted() {
  return flag != 0;
}

}  // namespace flurry::cli
