// Google Benchmark reporter that keeps each run's time and items/s, so a benchmark's main() can
// print ratios against a baseline measured in the same run (machines here are shared and noisy).
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace flurry::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  struct Figures {
    double realTimeNs = 0;
    double itemsPerSecond = 0;
    std::map<std::string, double> counters;  // the run's user counters, by name
  };
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      // "Function/arg", without decorations such as min_warmup_time or repeats.
      std::string key = r.run_name.function_name;
      if (!r.run_name.args.empty()) key += "/" + r.run_name.args;
      Figures& f = figures[key];
      f.realTimeNs = r.GetAdjustedRealTime() * multiplierToNs(r.time_unit);
      auto it = r.counters.find("items_per_second");
      if (it != r.counters.end()) f.itemsPerSecond = it->second;
      for (const auto& [name, counter] : r.counters) f.counters[name] = counter.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const Figures* find(const std::string& name) const {
    auto it = figures.find(name);
    return it == figures.end() ? nullptr : &it->second;
  }
  std::map<std::string, Figures> figures;

 private:
  static double multiplierToNs(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond:
        return 1;
      case benchmark::kMicrosecond:
        return 1e3;
      case benchmark::kMillisecond:
        return 1e6;
      case benchmark::kSecond:
        return 1e9;
    }
    return 1;
  }
};

}  // namespace flurry::bench
