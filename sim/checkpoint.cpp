#include "sim/checkpoint.h"

#include <cstring>
#include <sstream>
#include <string>

#include "base/fnv.h"
#include "sim/state_io.h"

namespace flurry::sim {
namespace {

constexpr char kMagic[8] = {'F', 'L', 'U', 'R', 'R', 'Y', 'C', 'K'};
// magic, version, precision, scene hash, method, dt, state hash, body bytes
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 4 + 8 + 8 + 8;
constexpr std::size_t kChecksumBytes = 8;

template <typename T>
T readAt(const std::vector<unsigned char>& bytes, std::size_t& at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  at += sizeof value;
  return value;
}

std::string hex(std::uint64_t value) {
  std::ostringstream out;
  out << std::hex << value;
  return out.str();
}

}  // namespace

std::uint64_t checkpointSceneHash(const Model& model) {
  return fnv1a(&model.seed, sizeof model.seed, fnv1a(&model.sourceHash, sizeof model.sourceHash));
}

std::vector<unsigned char> encodeCheckpoint(const Simulation& simulation) {
  const Model& model = simulation.model();
  std::vector<unsigned char> body;
  simulation.saveState(body);
  std::vector<unsigned char> out(kMagic, kMagic + sizeof kMagic);
  out.reserve(kHeaderBytes + body.size() + kChecksumBytes);
  appendBytes(out, kCheckpointVersion);
  appendBytes(out, std::uint32_t(model.precision == Precision::Float ? 1 : 0));
  appendBytes(out, checkpointSceneHash(model));
  appendBytes(out, std::uint32_t(model.method));
  appendBytes(out, model.dt);
  appendBytes(out, simulation.stateHash());
  appendBytes(out, std::uint64_t(body.size()));
  out.insert(out.end(), body.begin(), body.end());
  appendBytes(out, fnv1a(out.data(), out.size()));
  return out;
}

std::size_t checkpointSize(const Simulation& simulation) {
  return kHeaderBytes + simulation.savedStateBytes() + kChecksumBytes;
}

bool hasCheckpointMagic(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0;
}

Result<CheckpointInfo> readCheckpointInfo(const std::vector<unsigned char>& bytes) {
  if (!hasCheckpointMagic(bytes))
    return badInput("not a flurry checkpoint (no FLURRYCK magic number at its start)");
  if (bytes.size() < kHeaderBytes + kChecksumBytes)
    return badInput("truncated: " + std::to_string(bytes.size()) + " bytes, less than a header");
  std::size_t at = sizeof kMagic;
  CheckpointInfo info;
  info.version = readAt<std::uint32_t>(bytes, at);
  if (info.version != kCheckpointVersion)
    return badInput("checkpoint format version " + std::to_string(info.version) +
                    "; this flurry reads version " + std::to_string(kCheckpointVersion) +
                    ": save it again with this flurry");
  const auto precision = readAt<std::uint32_t>(bytes, at);
  info.sceneHash = readAt<std::uint64_t>(bytes, at);
  const auto method = readAt<std::uint32_t>(bytes, at);
  info.dt = readAt<double>(bytes, at);
  info.stateHash = readAt<std::uint64_t>(bytes, at);
  const auto body = readAt<std::uint64_t>(bytes, at);
  if (body > bytes.size() || bytes.size() - kHeaderBytes - kChecksumBytes != body)
    return badInput("truncated or padded: " + std::to_string(bytes.size()) +
                    " bytes where its header promises " +
                    std::to_string(kHeaderBytes + body + kChecksumBytes));
  std::size_t end = kHeaderBytes + std::size_t(body);
  const auto checksum = readAt<std::uint64_t>(bytes, end);
  if (checksum != fnv1a(bytes.data(), kHeaderBytes + std::size_t(body)))
    return badInput("corrupted: its checksum does not match its bytes");
  if (precision > 1 || method >= kAllMethods.size())
    return badInput("corrupted: an unknown precision or method code");
  info.precision = precision == 1 ? Precision::Float : Precision::Double;
  info.method = kAllMethods[method];
  info.step = stateStep(bytes.data() + kHeaderBytes, std::size_t(body));
  return info;
}

Result<CheckpointInfo> loadCheckpoint(const std::vector<unsigned char>& bytes,
                                      Simulation& simulation) {
  Result<CheckpointInfo> info = readCheckpointInfo(bytes);
  if (!info) return info;
  const Model& model = simulation.model();
  if (info->sceneHash != checkpointSceneHash(model))
    return badInput("a checkpoint of another scene or seed (scene hash " + hex(info->sceneHash) +
                    ", this scene's " + hex(checkpointSceneHash(model)) +
                    "): load it with the scene file and --seed it was saved with");
  const Precision precision = model.precision;
  if (info->precision != precision)
    return badInput(std::string("saved in ") +
                    (info->precision == Precision::Float ? "float" : "double") +
                    " precision, this scene simulates in " +
                    (precision == Precision::Float ? "float" : "double"));
  if (info->dt != model.dt) {
    std::ostringstream out;
    out.precision(17);
    out << "saved at dt = " << info->dt << " s, this run steps at dt = " << model.dt
        << " s: pass --dt " << info->dt;
    return badInput(out.str());
  }
  // The method is part of the state's meaning: the integrator's scratch is not stored, but a
  // state stepped on by another method is not the run that saved it.
  if (info->method != model.method)
    return badInput("saved by a run of " + std::string(methodName(info->method)) +
                    ", this run steps with " + std::string(methodName(model.method)) +
                    ": pass --method " + std::string(methodName(info->method)));
  const std::size_t body = bytes.size() - kHeaderBytes - kChecksumBytes;
  if (Status loaded = simulation.loadState(bytes.data() + kHeaderBytes, body, info->stateHash);
      !loaded)
    return loaded.error();
  return info;
}

}  // namespace flurry::sim
