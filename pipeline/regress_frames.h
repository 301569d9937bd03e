// The drawing half of `flurry regress`: a group of cases that share a scene, its overrides and
// a size is simulated once, up to its last requested frame, and each requested frame drawn as
// `flurry render -o x.png --at T` draws it (framed on the whole clip, with the scene's overlays),
// with the state hash at that frame. All groups share one GL context.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "regress/judge.h"
#include "regress/suite.h"
#include "render/context.h"
#include "sim/simulation.h"

namespace flurry::pipeline {

using regress::DrawnFrame;  // regress/judge.h

// Cases with the same scene, seed, method, dt and size: one simulation draws them all.
struct CaseGroup {
  std::vector<const regress::Case*> cases;
};
std::vector<CaseGroup> groupCases(const std::vector<const regress::Case*>& cases);

struct GroupFrames {
  std::map<std::int64_t, DrawnFrame> frames;                // by frame index
  std::map<std::string, std::vector<std::int64_t>> wanted;  // case name -> its frame indices
  std::map<std::string, Error> failed;  // the cases that cannot run (a frame past the clip)
  double seconds = 0;                   // simulating and drawing
};

// A group simulated, not yet drawn: the scene, each requested frame's draw list, statistics
// and state hash, and its overlays (a plot's series recorded). Made without GL, so groups can
// be simulated on threads of their own while another is drawn (`--jobs`).
struct SimulatedGroup;
struct SimulatedGroupDeleter {
  void operator()(SimulatedGroup* g) const;
};
using SimulatedGroupPtr = std::unique_ptr<SimulatedGroup, SimulatedGroupDeleter>;

// The group simulated; an Error (naming the scene) when none of its cases can run. A case whose
// frames are past the clip is in `failed`, and the others still run. `cacheFolder` holds
// method = "auto"'s choice, as `flurry render` keeps it beside its output. `stop` is polled
// between steps (Interrupted).
Result<SimulatedGroupPtr> simulateGroup(const CaseGroup& group, const std::string& cacheFolder,
                                        const sim::StopToken& stop = {});

// Its frames drawn, each as `flurry render --at` draws it, on the one GL context.
Result<GroupFrames> drawGroup(SimulatedGroup& group, render::GlContext& context);

}  // namespace flurry::pipeline
