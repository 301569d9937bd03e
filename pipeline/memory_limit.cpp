#include "pipeline/memory_limit.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace flurry::pipeline {

double parseByteSize(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v) || v < 0) return std::nan("");
  const std::string unit = end;
  const char* units = "KMGT";
  double scale = 1;
  if (unit.empty() || unit == "B") return v;
  for (int k = 0; units[k]; ++k) {
    scale *= 1024;
    if (unit == std::string(1, units[k]) || unit == std::string(1, units[k]) + "B" ||
        unit == std::string(1, units[k]) + "iB")
      return v * scale;
  }
  return std::nan("");
}

std::string bytesText(double bytes) {
  char text[64];
  if (bytes >= 1e9)
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  else if (bytes >= 1e7)
    std::snprintf(text, sizeof text, "%.0f MB", bytes / 1e6);
  else
    std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  return text;
}

double machineMemoryBytes() {
  double total = 0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kib = 0;
    meminfo >> kib;
    if (key == "MemTotal:") total = kib * 1024;
    meminfo.ignore(1 << 10, '\n');
  }
  // A container's limit (cgroup v2), "max" when there is none.
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  std::string limit;
  if (cgroup >> limit && limit != "max") {
    const double bytes = std::strtod(limit.c_str(), nullptr);
    if (bytes > 0 && (total == 0 || bytes < total)) total = bytes;
  }
  return total;
}

Status checkMemory(double bytes, double limit, const std::string& biggest) {
  const bool given = limit > 0;
  if (!given) limit = machineMemoryBytes();
  if (limit <= 0 || bytes <= limit) return {};
  std::ostringstream why;
  why << "needs about " << bytesText(bytes);
  if (!biggest.empty()) why << " (" << biggest << ")";
  why << ", more than " << (given ? "--max-memory, " : "this machine's memory, ")
      << bytesText(limit) << "; make the scene smaller";
  if (given) why << " or raise --max-memory";
  return badInput(why.str());
}

}  // namespace flurry::pipeline
