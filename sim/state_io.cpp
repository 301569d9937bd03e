#include "sim/state_io.h"

#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <tuple>

#include "base/fnv.h"

namespace flurry::sim {
namespace {

// Every stored array with its name, in file and hash order. A new State array goes here.
template <typename S>
auto storedArrays(S& s) {
  return std::tie(s.phase, s.mass, s.invMass, s.birth, s.death, s.settled, s.size, s.brightness,
                  s.colour, s.alive, s.emitted, s.trail, s.paths);
}
constexpr const char* kArrayNames[] = {"phase",   "mass",  "invMass",    "birth",  "death",
                                       "settled", "size",  "brightness", "colour", "alive",
                                       "emitted", "trail", "paths"};

static_assert(std::size(kArrayNames) ==
              std::tuple_size_v<decltype(storedArrays(std::declval<State<double>&>()))>);

struct Reader {
  const unsigned char* data;
  std::size_t size, at = 0;
  template <typename T>
  bool read(T& value) {
    if (size - at < sizeof value) return false;
    std::memcpy(&value, data + at, sizeof value);
    at += sizeof value;
    return true;
  }
};

}  // namespace

template <typename Real>
std::uint64_t stateHash(const State<Real>& s) {
  std::uint64_t h = fnv1a(&s.step, sizeof s.step);
  std::apply(
      [&](const auto&... arrays) {
        ((h = fnv1a(arrays.data(), arrays.size() * sizeof arrays[0], h)), ...);
      },
      storedArrays(s));
  return h;
}

template <typename Real>
void writeState(const State<Real>& s, std::vector<unsigned char>& out) {
  appendBytes(out, std::int32_t(s.dim));
  appendBytes(out, std::uint64_t(s.count));
  appendBytes(out, std::int64_t(s.step));
  std::apply(
      [&](const auto&... arrays) {
        auto one = [&](const auto& a) {
          const std::uint64_t bytes = a.size() * sizeof a[0];
          appendBytes(out, bytes);
          const auto* p = reinterpret_cast<const unsigned char*>(a.data());
          out.insert(out.end(), p, p + bytes);
        };
        (one(arrays), ...);
      },
      storedArrays(s));
}

template <typename Real>
std::size_t stateBytes(const State<Real>& s) {
  std::size_t bytes = sizeof(std::int32_t) + sizeof(std::uint64_t) + sizeof(std::int64_t);
  std::apply([&](const auto&... arrays) { ((bytes += 8 + arrays.size() * sizeof arrays[0]), ...); },
             storedArrays(s));
  return bytes;
}

std::int64_t stateStep(const unsigned char* data, std::size_t size) {
  Reader in{data, size};
  std::int32_t dim = 0;
  std::uint64_t count = 0;
  std::int64_t step = 0;
  return in.read(dim) && in.read(count) && in.read(step) ? step : 0;
}

template <typename Real>
Status readState(const unsigned char* data, std::size_t size, State<Real>& s) {
  Reader in{data, size};
  std::int32_t dim = 0;
  std::uint64_t count = 0;
  std::int64_t step = 0;
  if (!in.read(dim) || !in.read(count) || !in.read(step))
    return badInput("truncated: the state ends early");  // stateStep() reads the same three
  if (dim != s.dim || count != s.count)
    return badInput("its state has " + std::to_string(count) + " particles in " +
                    std::to_string(dim) + "D, this scene " + std::to_string(s.count) + " in " +
                    std::to_string(s.dim) + "D");
  if (step < 0) return badInput("corrupted: a negative step count");
  s.step = step;
  std::optional<std::string> error;
  std::size_t index = 0;
  std::apply(
      [&](auto&... arrays) {
        auto one = [&](auto& a) {
          if (error) return;
          const char* name = kArrayNames[index++];
          std::uint64_t bytes = 0;
          if (!in.read(bytes)) {
            error = std::string("truncated: the state ends before its ") + name + " array";
            return;
          }
          const std::uint64_t expected = a.size() * sizeof a[0];
          if (bytes != expected) {
            error = std::string("its ") + name + " array holds " + std::to_string(bytes) +
                    " bytes, this scene's " + std::to_string(expected);
            return;
          }
          if (in.size - in.at < bytes) {
            error = std::string("truncated: the state ends inside its ") + name + " array";
            return;
          }
          if (bytes) std::memcpy(a.data(), in.data + in.at, bytes);
          in.at += bytes;
        };
        (one(arrays), ...);
      },
      storedArrays(s));
  if (error) return badInput(*error);
  if (in.at != in.size)
    return badInput("corrupted: " + std::to_string(in.size - in.at) + " bytes after the state");
  s.moving.rebuild(s.invMass);
  return {};
}

namespace {

// The first index of `a` whose value fails `ok`, or -1.
template <typename T, typename Ok>
std::ptrdiff_t firstBad(const std::vector<T>& a, Ok ok) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!ok(a[i])) return std::ptrdiff_t(i);
  return -1;
}

std::string badValue(const char* array, std::ptrdiff_t index, const char* wanted) {
  return "corrupted: its " + std::string(array) + " array holds a value at index " +
         std::to_string(index) + " that is not " + wanted;
}

}  // namespace

template <typename Real>
Status checkStateValues(const State<Real>& s) {
  if (s.step > (std::int64_t(1) << 53))
    return badInput("corrupted: step " + std::to_string(s.step) +
                    " is past 2^53, where a run's time would no longer be exact");
  auto finite = [](auto v) { return std::isfinite(v); };
  auto nonNegative = [](auto v) { return std::isfinite(v) && v >= 0; };
  std::ptrdiff_t at = -1;
  if ((at = firstBad(s.phase, finite)) >= 0) return badInput(badValue("phase", at, "finite"));
  if ((at = firstBad(s.mass, nonNegative)) >= 0)
    return badInput(badValue("mass", at, "a finite mass >= 0"));
  if ((at = firstBad(s.invMass, nonNegative)) >= 0)
    return badInput(badValue("invMass", at, "a finite 1/mass >= 0"));
  for (const auto* times : {&s.birth, &s.death})
    if ((at = firstBad(*times, finite)) >= 0)
      return badInput(badValue(times == &s.birth ? "birth" : "death", at, "a finite time"));
  // Settled: when a particle came to rest, +inf while it moves.
  if ((at = firstBad(s.settled, [](double t) {
         return !std::isnan(t) && t > -std::numeric_limits<double>::infinity();
       })) >= 0)
    return badInput(badValue("settled", at, "a time or +inf"));
  for (const auto* look : {&s.size, &s.brightness, &s.colour, &s.trail, &s.paths})
    if ((at = firstBad(*look, finite)) >= 0)
      return badInput(badValue(look == &s.size         ? "size"
                               : look == &s.brightness ? "brightness"
                               : look == &s.colour     ? "colour"
                               : look == &s.trail      ? "trail"
                                                       : "paths",
                               at, "finite"));
  if ((at = firstBad(s.alive, [](std::uint8_t a) { return a <= 1; })) >= 0)
    return badInput(badValue("alive", at, "0 or 1"));
  if ((at = firstBad(s.emitted, [](std::int64_t n) { return n >= 0; })) >= 0)
    return badInput(badValue("emitted", at, "a count >= 0"));
  return {};
}

template Status checkStateValues(const State<float>&);
template Status checkStateValues(const State<double>&);
template std::uint64_t stateHash(const State<float>&);
template std::uint64_t stateHash(const State<double>&);
template std::size_t stateBytes(const State<float>&);
template std::size_t stateBytes(const State<double>&);
template void writeState(const State<float>&, std::vector<unsigned char>&);
template void writeState(const State<double>&, std::vector<unsigned char>&);
template Status readState(const unsigned char*, std::size_t, State<float>&);
template Status readState(const unsigned char*, std::size_t, State<double>&);

}  // namespace flurry::sim
