// The whole State as bytes and back (the body of a checkpoint, sim/checkpoint.h), and its
// determinism hash. Both walk the same list of arrays, so nothing a step changes can be left out
// of one and not the other.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "base/error.h"
#include "sim/state.h"

namespace flurry::sim {

// FNV-1a over the step count and the raw bytes of every stored array, in the order of
// writeState. MovingBlocks is derived from invMass, so it is not hashed.
template <typename Real>
std::uint64_t stateHash(const State<Real>& s);

// The raw bytes of a trivially copyable value, appended (native byte order).
template <typename T>
void appendBytes(std::vector<unsigned char>& out, const T& value) {
  const auto* p = reinterpret_cast<const unsigned char*>(&value);
  out.insert(out.end(), p, p + sizeof value);
}

// The number of bytes writeState appends for s, without writing them.
template <typename Real>
std::size_t stateBytes(const State<Real>& s);

// Appends dim, count, step and each array (its byte length, then its bytes; native byte order).
template <typename Real>
void writeState(const State<Real>& s, std::vector<unsigned char>& out);

// Reads what writeState wrote into s, which must already have this model's shape (the arrays
// sized as a fresh simulation of the same model sizes them); every length must match. On
// success the derived bookkeeping is rebuilt; on failure (BadInput, saying which) s may hold
// part of the data (callers read into a scratch state).
// The step count a writeState body holds (0 if it is too short for one).
std::int64_t stateStep(const unsigned char* data, std::size_t size);

template <typename Real>
Status readState(const unsigned char* data, std::size_t size, State<Real>& s);

// The values of a read state that no model could accept, whatever it is: a step past 2^53 (its
// time would not be exact), a non-finite position, velocity, mass, time or look, a negative
// mass, a slot alive flag other than 0 or 1, a negative birth count. A checkpoint's checksum and
// hash only say that the bytes are the ones written; these say they are a state. The model's own
// checks (births due, the initial particles alive) are the Lifecycle's.
template <typename Real>
Status checkStateValues(const State<Real>& s);

}  // namespace flurry::sim
