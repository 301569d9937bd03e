#include "study/auto_method.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "base/fnv.h"
#include "io/output_file.h"
#include "json/json.h"
#include "study/accuracy.h"

namespace flurry::study {
namespace {

std::string cacheKey(const sim::Model& model) {
  char params[64];
  std::snprintf(params, sizeof params, "|%.17g|%.17g", model.tolerance, model.duration);
  // The scene file's FNV-1a, continued over the parameters.
  const std::uint64_t h = fnv1a(params, std::strlen(params), model.sourceHash);
  char key[24];
  std::snprintf(key, sizeof key, "%016" PRIx64, h);
  return key;
}

// Reads {"key": "...", "method": "...", "dt": ...} as written below; false if absent, stale
// or not that (a cache is only ever a shortcut: the choice is made again).
bool readCache(const std::string& path, const std::string& key, sim::Method& method, double& dt) {
  // A cache is a line of JSON; anything else (a FIFO, a huge file) is no cache.
  const Result<std::string> text = io::readTextFile(path, 1 << 16, "method cache");
  if (!text) return false;
  const Result<json::Value> root = json::parse(*text, path);
  if (!root) return false;
  const json::Value* k = root->find("key");
  const json::Value* m = root->find("method");
  const json::Value* d = root->find("dt");
  if (!k || !m || !d || k->type != json::Value::Type::String || k->string != key ||
      m->type != json::Value::Type::String || d->type != json::Value::Type::Number)
    return false;
  const auto parsed = sim::parseMethod(m->string);
  if (!parsed || !(d->number > 0)) return false;
  method = *parsed;
  dt = d->number;
  return true;
}

}  // namespace

Status resolveAutoMethod(sim::Model& model, const SourceLocation& method,
                         const std::string& cachePath, bool quiet, const sim::StopToken& stop) {
  if (!model.autoMethod) return {};
  const std::string key = cacheKey(model);
  if (!cachePath.empty() && readCache(cachePath, key, model.method, model.dt)) {
    if (!quiet)
      std::fprintf(stderr, "method auto: %s at dt = %.6g s (cached in %s)\n",
                   std::string(sim::methodName(model.method)).c_str(), model.dt, cachePath.c_str());
    return {};
  }
  // Said before the study, for what the user runs (a render, a sim), not for an accuracy study:
  // the study's own message said to remove the tables.
  if (!model.colliders.empty() || !model.emitters.empty())
    return badInput(std::string("method = \"auto\" chooses by an accuracy study, which cannot "
                                "follow ") +
                        (model.colliders.empty() ? "particles an [[emitter]] adds"
                                                 : "contact with a [[collider]]") +
                        ": give the method and dt, e.g. method = \"symplectic_euler\" and "
                        "dt = 0.001 (docs/methods.md)",
                    method);
  study::Choice choice;
  if (Status chosen = study::chooseMethod(model, choice, stop); !chosen)
    return chosen.error().kind == ErrorKind::Interrupted ? chosen
                                                         : badInput(chosen.error().message, method);
  model.method = choice.method;
  model.dt = choice.dt;
  if (!quiet) std::fprintf(stderr, "%s\n", choice.reason.c_str());
  if (!cachePath.empty()) {
    io::OutputFile f(cachePath);
    if (f.ok())
      std::fprintf(f.file(),
                   "{\"key\": \"%s\", \"method\": \"%s\", \"dt\": %.17g, \"reason\": %s}\n",
                   key.c_str(), std::string(sim::methodName(choice.method)).c_str(), choice.dt,
                   json::quote(choice.reason).c_str());
    if (Status written = f.commit(); !written)
      std::cerr << "flurry: could not cache the choice: " << written.error().message << "\n";
  }
  return {};
}

}  // namespace flurry::study
