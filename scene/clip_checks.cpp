#include "scene/clip_checks.h"

#include <sstream>

#include "render/view.h"
#include "sim/simulation.h"

namespace flurry::scene {

Status checkClipLength(double duration, double fps, double prewarm, double dt) {
  if (Status ok = sim::checkStepCount("duration", duration, dt); !ok) return ok;
  if (Status ok = sim::checkStepCount("prewarm", prewarm, dt); !ok) return ok;
  if (duration * fps <= kMaxFrames) return {};
  std::ostringstream why;
  why << "duration x fps = " << duration << " s x " << fps << " frames/s = " << duration * fps
      << " frames, more than one clip has (1e7); give a shorter --duration or a lower --fps";
  return badInput(why.str());
}

Status checkStepSpan(const std::string& what, double t, double dt) {
  if (Status ok = sim::checkStepCount(what.c_str(), t, dt); !ok) return ok;
  // The run's own count: sim::stepAtOrBefore, as every stepping loop counts to t.
  if (sim::stepAtOrBefore(t, dt) >= 1) return {};
  std::ostringstream why;
  why << what << " / dt = " << t << " s / " << dt << " s = " << t / dt
      << " steps, less than one step; give a smaller dt or a longer " << what;
  return badInput(why.str());
}

std::optional<std::int64_t> frameInClip(double t, double fps, std::int64_t frames) {
  // round(x) >= frames exactly when x >= frames - 0.5 (llround rounds half away from zero).
  if (!(t * fps < double(frames) - 0.5)) return std::nullopt;
  return render::frameAtTime(t, fps);
}

}  // namespace flurry::scene
