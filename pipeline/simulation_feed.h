// The simulation runs on its own thread one frame ahead of the drawing: while the caller (the GL
// thread) draws frame n, frame n+1 is simulated and its draw list built. Two lists are in
// flight, so memory stays flat; the frames and their order are those of a loop doing both.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "base/error.h"
#include "sim/draw_list.h"
#include "sim/simulation.h"

namespace flurry::pipeline {

struct PreparedClip;  // pipeline/clip_preparation.h

// Steps `sim` to the last step at or before time t, as the feed does between frames, checking
// for a blow-up after each step and for a stop request before it: BlowUp (describeBlowUp's message)
// or Interrupted. For the passes without a feed: a plot's series, `flurry regress`'s frames.
Status stepTo(sim::Simulation& sim, double t, const sim::StopToken& stop = {});

// A blow-up met while stepping to frame `frame`: its message (the step, the particle, a hint) and
// the first frame not drawn, as the feed and the preparation pass both report it.
Error blowUpBeforeFrame(const Error& blowUp, std::int64_t frame);

class SimulationFeed {
 public:
  // What overlays may show of the state drawn (render/text_template.h placeholders).
  struct Stats {
    std::size_t alive = 0;  // particles alive
    double energy = 0;      // J, kinetic + gravitational + elastic (when asked for)
    double kinetic = 0;     // J (when asked for)
  };
  // The stats of the state `sim` is in; the energies only when asked for.
  static Stats statsOf(const sim::Simulation& sim, bool energies);
  struct Frame {
    const sim::DrawList* list = nullptr;
    std::int64_t index = 0;  // frame number in the clip
    double time = 0;         // simulated seconds: prewarm + index / fps
    const Stats* stats = nullptr;
  };

  // Frames [first, last) of a clip whose frame 0 is the state at `start` seconds (the scene's
  // prewarm, or a loaded checkpoint's time). `simulation`, when given, is at or before it (a
  // loaded checkpoint); else a simulation of `model` (which must outlive the feed) is created on
  // the feed's thread, beside the caller's GL set-up.
  // `energies`: fill Stats' energies (a pass over the state and the springs a frame).
  // `hashes`: record each frame's sim::stateHash (a pass over the state a frame), for
  // stateHashes().
  // `stop` is polled between steps (Interrupted).
  SimulationFeed(const sim::Model& model, std::unique_ptr<sim::Simulation> simulation, double start,
                 double fps, std::int64_t first, std::int64_t last, bool energies = false,
                 bool hashes = false, sim::StopToken stop = {});
  // The frames [first, last) of `prepared` (pipeline/clip_preparation.h), which kept them all or
  // up to the end it reports: handed out in order without simulating again, and ended as the
  // pass ended (a blow-up at the same frame).
  explicit SimulationFeed(std::shared_ptr<const PreparedClip> prepared);
  ~SimulationFeed();  // stops the simulation thread
  SimulationFeed(const SimulationFeed&) = delete;
  SimulationFeed& operator=(const SimulationFeed&) = delete;

  // The next frame, in order (blocks while it is simulated); its list stays valid until
  // release(). False when no frame is left: end() says why.
  // `waiting`, when given, is called about every 0.1 s while the next frame is not ready (on the
  // caller's thread: progress during the prewarm).
  bool next(Frame& frame, const std::function<void()>& waiting = {});
  // The simulated time the feed's run has reached (s; the prewarm's progress).
  double simulatedTime() const { return simulatedTime_.load(std::memory_order_relaxed); }
  void release();  // the frame from next() is drawn: its list may be refilled

  // Why no frame is left: OK when the clip was simulated to its end (or is still running); an
  // Error of kind BlowUp (the step, the particle, a hint and the first frame not written),
  // Interrupted, or BadInput for running out of memory (what failed).
  Status end() const;
  double blowUpTime() const;  // after a BlowUp: the simulated time of the step that blew up
  // With `hashes`: the state hash of each frame handed out so far, frame `first` first.
  std::vector<std::uint64_t> stateHashes() const;

 private:
  void run(const sim::Model& model, double start, double fps, std::int64_t first,
           std::int64_t last);
  void replay();
  enum class End { Running, Done, Interrupted, BlowUp, OutOfMemory };
  void finish(End end, std::string message = {});

  std::unique_ptr<sim::Simulation> simulation_;
  std::shared_ptr<const PreparedClip> prepared_;  // replaying: the lists are its
  std::vector<sim::DrawList> lists_;
  std::vector<Stats> stats_;  // one per list
  bool energies_ = false, hashes_ = false;
  std::vector<std::uint64_t> stateHashes_;
  std::vector<int> free_;  // indices into lists_
  std::deque<Frame> ready_;
  int current_ = -1;  // the list next() handed out
  End end_ = End::Running;
  std::string blowUp_;
  double blowUpTime_ = 0;
  std::atomic<bool> stop_{false};
  sim::StopToken stopToken_;
  std::atomic<double> simulatedTime_{0};
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

}  // namespace flurry::pipeline
