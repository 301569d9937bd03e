// The memory a command will need, checked before it allocates: against --max-memory when given,
// else against the machine's memory (the smaller of MemTotal and the cgroup's memory.max).
#pragma once

#include <string>

#include "base/error.h"

namespace flurry::pipeline {

// What a process holds before any scene (the libraries; for a render Mesa and LLVM too), from
// peak RSS: `flurry sim` of one particle 91 MB, `flurry render` of one at 64x64 134 MB.
inline constexpr double kSimProcessBytes = 90e6;
inline constexpr double kRenderProcessBytes = 130e6;

// "512M", "4G", "1.5G", "100000" (bytes); K, M, G, T are powers of 1024. Negative or NaN: none.
double parseByteSize(const std::string& text);
// "1.2 GB"
std::string bytesText(double bytes);
// The machine's memory in bytes (0 when it cannot be read).
double machineMemoryBytes();

// BadInput "needs about 15.4 GB (trail samples ...), more than the 24 GB this machine has; ...",
// naming what takes the most when `biggest` says so. `limit` 0: the machine's memory.
Status checkMemory(double bytes, double limit, const std::string& biggest);

}  // namespace flurry::pipeline
