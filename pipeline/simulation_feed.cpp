#include "pipeline/simulation_feed.h"

#include <chrono>
#include <new>

#include "pipeline/clip_preparation.h"
#include "sim/draw.h"
#include "sim/simulation.h"

namespace flurry::pipeline {

Status stepTo(sim::Simulation& sim, double t, const sim::StopToken& stop) {
  return sim.advanceTo(sim::stepAtOrBefore(t, sim.model().dt), stop);
}

Error blowUpBeforeFrame(const Error& blowUp, std::int64_t frame) {
  return Error{
      ErrorKind::BlowUp,
      blowUp.message + " (before frame " + std::to_string(frame) + ", which is not written)",
      {}};
}

SimulationFeed::Stats SimulationFeed::statsOf(const sim::Simulation& sim, bool energies) {
  Stats stats;
  stats.alive = sim.aliveCount();
  if (energies) {
    stats.energy = sim.energy();
    stats.kinetic = sim.kineticEnergy();
  }
  return stats;
}

SimulationFeed::SimulationFeed(const sim::Model& model, std::unique_ptr<sim::Simulation> simulation,
                               double start, double fps, std::int64_t first, std::int64_t last,
                               bool energies, bool hashes, sim::StopToken stop)
    : simulation_(std::move(simulation)),
      lists_(2),
      stats_(2),
      energies_(energies),
      hashes_(hashes),
      free_{0, 1},
      stopToken_(std::move(stop)) {
  if (simulation_) simulatedTime_ = simulation_->time();  // a resumed run is past its prewarm
  thread_ = std::thread([this, &model, start, fps, first, last] {
    try {
      run(model, start, fps, first, last);
    } catch (const std::bad_alloc&) {  // an exception must not leave a thread: it would abort
      finish(End::OutOfMemory,
             "out of memory while simulating (the state or a draw list); give --max-memory to "
             "be told before a run starts, or make the scene smaller");
    }
  });
}

SimulationFeed::SimulationFeed(std::shared_ptr<const PreparedClip> prepared)
    : prepared_(std::move(prepared)) {
  thread_ = std::thread([this] { replay(); });
}

void SimulationFeed::replay() {
  {
    std::lock_guard lock(mutex_);
    for (const PreparedFrame& f : prepared_->frames) {
      ready_.push_back({&f.list, f.index, f.time, &f.stats});
      stateHashes_.push_back(f.stateHash);
    }
    blowUpTime_ = prepared_->blowUpTime;
  }
  const Status& end = prepared_->end;
  if (end) return finish(End::Done);
  if (end.error().kind == ErrorKind::Interrupted) return finish(End::Interrupted);
  finish(End::BlowUp, end.error().message);
}

SimulationFeed::~SimulationFeed() {
  {
    std::lock_guard lock(mutex_);  // under the lock, or a waiting thread could miss it
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SimulationFeed::finish(End end, std::string message) {
  {
    std::lock_guard lock(mutex_);
    end_ = end;
    blowUp_ = std::move(message);
  }
  changed_.notify_all();
}

void SimulationFeed::run(const sim::Model& model, double start, double fps, std::int64_t first,
                         std::int64_t last) {
  if (!simulation_) simulation_ = sim::Simulation::create(model);
  sim::Simulation* simulation = simulation_.get();
  for (std::int64_t frame = 0; frame < last; ++frame) {
    const double t = start + double(frame) / fps;
    const std::int64_t target = sim::stepAtOrBefore(t, model.dt);
    const Status reached = simulation->advanceTo(target, [this, simulation] {
      simulatedTime_.store(simulation->time(), std::memory_order_relaxed);
      return stop_ || (stopToken_ && stopToken_());
    });
    if (!reached && reached.error().kind == ErrorKind::Interrupted) return finish(End::Interrupted);
    if (!reached) {
      {
        std::lock_guard lock(mutex_);
        blowUpTime_ = simulation->time();  // the step that blew up
      }
      return finish(End::BlowUp, blowUpBeforeFrame(reached.error(), frame).message);
    }
    if (frame < first) continue;
    int slot = -1;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !free_.empty(); });
      if (stop_) return;
      slot = free_.back();
      free_.pop_back();
    }
    lists_[std::size_t(slot)].clear();
    sim::appendToDrawList(*simulation, lists_[std::size_t(slot)]);
    Stats& stats = stats_[std::size_t(slot)];
    stats = statsOf(*simulation, energies_);
    const std::uint64_t hash = hashes_ ? simulation->stateHash() : 0;
    {
      std::lock_guard lock(mutex_);
      ready_.push_back({&lists_[std::size_t(slot)], frame, t, &stats});
      if (hashes_) stateHashes_.push_back(hash);
    }
    changed_.notify_all();
  }
  finish(End::Done);
}

bool SimulationFeed::next(Frame& frame, const std::function<void()>& waiting) {
  std::unique_lock lock(mutex_);
  const auto ready = [&] { return !ready_.empty() || end_ != End::Running; };
  if (!waiting) changed_.wait(lock, ready);
  while (!changed_.wait_for(lock, std::chrono::milliseconds(100), ready)) {
    lock.unlock();
    waiting();
    lock.lock();
  }
  if (ready_.empty()) return false;  // frames simulated before the end are drawn first
  frame = ready_.front();
  ready_.pop_front();
  if (!prepared_) current_ = int(frame.list - lists_.data());
  return true;
}

void SimulationFeed::release() {
  {
    std::lock_guard lock(mutex_);
    if (current_ >= 0) free_.push_back(current_);
    current_ = -1;
  }
  changed_.notify_all();
}

Status SimulationFeed::end() const {
  std::lock_guard lock(mutex_);
  switch (end_) {
    case End::Running:
    case End::Done:
      return {};
    case End::Interrupted:
      return Error{ErrorKind::Interrupted, "interrupted", {}};
    case End::BlowUp:
      return Error{ErrorKind::BlowUp, blowUp_, {}};
    case End::OutOfMemory:
      return badInput(blowUp_);
  }
  return {};  // not reached: every End is a case above
}

double SimulationFeed::blowUpTime() const {
  std::lock_guard lock(mutex_);
  return blowUpTime_;
}

std::vector<std::uint64_t> SimulationFeed::stateHashes() const {
  std::lock_guard lock(mutex_);
  return stateHashes_;
}

}  // namespace flurry::pipeline
