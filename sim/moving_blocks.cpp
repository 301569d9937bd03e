#include "sim/moving_blocks.h"

#include <algorithm>

namespace flurry::sim {

const std::vector<MovingBlocks::Run>& MovingBlocks::runs() const {
  if (!stale_) return runs_;
  runs_.clear();
  for (std::size_t b = 0; b < perBlock_.size(); ++b) {
    if (perBlock_[b] == 0) continue;
    const std::size_t begin = b * kBlock, end = std::min(n_, begin + kBlock);
    if (!runs_.empty() && runs_.back()[1] == begin)
      runs_.back()[1] = end;
    else
      runs_.push_back({begin, end});
  }
  stale_ = false;
  return runs_;
}

}  // namespace flurry::sim
