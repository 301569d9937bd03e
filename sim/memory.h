// What a simulation will hold in memory, estimated from its model before anything is allocated:
// a scene that cannot fit is refused with the figure instead of failing mid-run.
#pragma once

#include <string>

#include "sim/model.h"

namespace flurry::sim {

// Bytes, by what holds them: an upper bound of the arrays' sizes, computed in double so that no
// count overflows it.
struct MemoryEstimate {
  double particles = 0;  // the state, the integrator's scratch, the model's copies, emitter slots
  double springs = 0;    // with implicit_euler, the Jacobian's triplets and matrix
  double trails = 0;     // the trail samples: emitters' and [[trail]]s'
  double drawLists = 0;  // the draw lists in flight
  double total() const { return particles + springs + trails + drawLists; }
  // "2e+07 particle slots: 4.1 GB": the largest part, for a refusal's message.
  std::string largest() const;
};

// `drawLists`: how many a consumer keeps at once (the render's feed: 3; `flurry sim`: 0).
MemoryEstimate estimateMemory(const Model& model, int drawLists);

}  // namespace flurry::sim
