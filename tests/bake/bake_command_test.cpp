// `flurry bake` end to end, without GL: the checkpoints and the manifest, checked against
// `flurry sim`'s state hashes; bad options; a failed or interrupted bake leaves no manifest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "bake/chunk_record.h"
#include "json/json.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/tiny_scenes.h"

namespace {

namespace fs = std::filesystem;
using flurry::json::Value;
using flurry::test::runFlurry;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "state hash 0123456789abcdef" from flurry sim's summary line.
std::string hashIn(const std::string& output) {
  const auto at = output.find("state hash ");
  return at == std::string::npos ? "" : output.substr(at + 11, 16);
}

class BakeCommand : public flurry::test::TempDirTest {
 protected:
  std::string scene() {
    std::ofstream(dir_ / "fountain.toml") << flurry::test::kFramedFountain;
    return (dir_ / "fountain.toml").string();
  }
  Value manifest(const fs::path& bake) {
    auto parsed = flurry::json::parse(read(bake / "manifest.json"), "manifest.json");
    EXPECT_TRUE(bool(parsed)) << (parsed ? "" : parsed.error().message);
    return parsed ? *parsed : Value{};
  }
};

// Every 0.3 s of the clip's 0 .. 1.45 s, and at its start (the 0.25 s prewarm): steps 0, 25,
// 30, 60, 90, 120 at dt = 0.01, each the state `flurry sim` reaches at that time.
TEST_F(BakeCommand, CheckpointsEverySAndAtTheClipsStartAreSimsStates) {
  const std::string fountain = scene();
  const fs::path bake = dir_ / "bake";
  auto r = runFlurry("bake " + fountain + " --every 0.3 -q -o " + bake.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const Value m = manifest(bake);
  EXPECT_EQ(m.find("version")->number, 1);
  EXPECT_EQ(m.find("scene")->string, fountain);
  EXPECT_EQ(m.find("scene_hash")->string.size(), 16u);
  EXPECT_EQ(m.find("seed")->number, 11);
  EXPECT_EQ(m.find("method")->string, "symplectic_euler");
  EXPECT_EQ(m.find("dt")->number, 0.01);
  EXPECT_EQ(m.find("fps")->number, 10);
  EXPECT_EQ(m.find("prewarm")->number, 0.25);
  EXPECT_EQ(m.find("duration")->number, 1.2);
  EXPECT_EQ(m.find("frames")->number, 12);
  EXPECT_EQ(m.find("bounds")->type, Value::Type::Object);  // no camera: the clip's box
  EXPECT_EQ(m.find("camera")->find("kind")->string, "perspective");
  const std::vector<Value>& list = m.find("checkpoints")->array;
  const std::vector<int> steps = {0, 25, 30, 60, 90, 120};
  ASSERT_EQ(list.size(), steps.size());
  for (std::size_t k = 0; k < steps.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "state_%06zu.flck", k);
    EXPECT_EQ(list[k].find("file")->string, name);
    EXPECT_TRUE(fs::exists(bake / name)) << name;
    EXPECT_EQ(list[k].find("step")->number, steps[k]);
    EXPECT_EQ(list[k].find("time")->number, steps[k] * 0.01);
    auto sim = runFlurry("sim " + fountain + " --steps " + std::to_string(steps[k]));
    EXPECT_EQ(list[k].find("state_hash")->string, hashIn(sim.output)) << sim.output;
  }
  // The same checkpoints with 2 threads; a scene with a camera records no box.
  const fs::path two = dir_ / "two";
  ASSERT_EQ(runFlurry("bake " + fountain + " --every 0.3 -q --threads 2 -o " + two.string()).status,
            0);
  for (std::size_t k = 0; k < steps.size(); ++k)
    EXPECT_EQ(manifest(two).find("checkpoints")->array[k].find("state_hash")->string,
              list[k].find("state_hash")->string);
  const std::string points = std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/points.toml";
  ASSERT_EQ(runFlurry("bake " + points + " --every 0.5 -q -o " + (dir_ / "cam").string()).status,
            0);
  EXPECT_EQ(manifest(dir_ / "cam").find("bounds")->type, Value::Type::Null);
  EXPECT_EQ(manifest(dir_ / "cam").find("checkpoints")->array.size(), 3u);  // 0, 0.5, 1 s
}

TEST_F(BakeCommand, OptionsReplaceTheScenesSeedMethodAndDt) {
  const std::string fountain = scene();
  const fs::path bake = dir_ / "bake";
  auto r = runFlurry("bake " + fountain + " --every 1 --seed 5 --method rk4 --dt 0.005 -o " +
                     bake.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("manifest.json"), std::string::npos) << r.output;
  const Value m = manifest(bake);
  EXPECT_EQ(m.find("seed")->number, 5);
  EXPECT_EQ(m.find("method")->string, "rk4");
  EXPECT_EQ(m.find("dt")->number, 0.005);
  auto sim = runFlurry("sim " + fountain + " --method rk4 --dt 0.005 --steps 200");
  EXPECT_NE(m.find("checkpoints")->array[2].find("state_hash")->string, hashIn(sim.output))
      << "seed 5 must differ from the scene's 11";
}

TEST_F(BakeCommand, BadOptionsNameTheOptionAndWriteNothing) {
  const std::string fountain = scene();
  const std::string out = " -o " + (dir_ / "bake").string();
  for (const char* bad : {" --every 0", " --every -1", " --every x", " --every nan"}) {
    auto r = runFlurry("bake " + fountain + bad + out);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--every"), std::string::npos) << bad << ": " << r.output;
  }
  auto r = runFlurry("bake " + fountain + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--every"), std::string::npos) << r.output;
  r = runFlurry("bake " + fountain + " --every 0.5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--output"), std::string::npos) << r.output;
  r = runFlurry("bake " + fountain + " --every 1e-9" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("give a larger --every"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bake/manifest.json"));
  r = runFlurry("bake " + fountain + " --every 0.5 -o /proc/flurry-cannot-write");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("choose a writable -o DIR"), std::string::npos) << r.output;
  r = runFlurry("bake " + fountain + " --every 0.5 --method nope" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--method"), std::string::npos) << r.output;
}

// A blow-up exits 3 and an interrupted bake 130; neither leaves a manifest, not even the one an
// earlier bake wrote into the folder (its checkpoints are being overwritten).
TEST_F(BakeCommand, AFailedOrInterruptedBakeLeavesNoManifest) {
  std::ofstream(dir_ / "stiff.toml") << flurry::test::kBlowUp;
  const fs::path bake = dir_ / "bake";
  const std::string stiff = (dir_ / "stiff.toml").string();
  ASSERT_EQ(
      runFlurry("bake " + stiff + " --every 0.1 --method implicit_euler -q -o " + bake.string())
          .status,
      0);
  ASSERT_TRUE(fs::exists(bake / "manifest.json"));
  auto r = runFlurry("bake " + stiff + " --every 0.1 -q -o " + bake.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("numerical blow-up"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bake / "manifest.json"));
  // Snow's 13,500 flakes a second take minutes to bake: interrupted 3 s in (at 1 s, under ASan
  // on a loaded box, the signal came before main had caught SIGINT: status 130, no message).
  const std::string snow = std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml";
  r = flurry::test::runShell("timeout --foreground --preserve-status -s INT 3 " +
                             std::string(FLURRY_BINARY) + " bake " + snow + " --every 1 -o " +
                             bake.string() + " 2>&1");
  EXPECT_EQ(r.status, 130) << r.output;
  EXPECT_NE(r.output.find("no manifest"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bake / "manifest.json"));
  for (const auto& e : fs::directory_iterator(bake))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// A chunk record vouches for frame k only through the file the render writes for k
// (frame_0000k.png), listed once, a regular file with the recorded hash (issue 29): a record that
// names frame 3 for every index of 2..5 once skipped the chunk with frames 4 and 5 missing.
TEST_F(BakeCommand, AChunkRecordsFileIsTiedToItsIndexOnceAndARegularFile) {
  using flurry::bake::ChunkRecord;
  const fs::path frames = dir_ / "frames";
  fs::create_directories(frames);
  flurry::bake::ChunkRecord want;
  want.scene = "fountain.toml", want.sceneHash = 7, want.seed = 11;
  want.first = 2, want.last = 6, want.width = 96, want.height = 64;
  want.method = "symplectic_euler", want.dt = 0.01, want.fps = 10, want.start = 0.25;
  want.duration = 1.2;
  for (int k = 2; k < 6; ++k)
    std::ofstream(frames / ("frame_0000" + std::to_string(k) + ".png")) << "png " << k;
  ASSERT_TRUE(bool(flurry::bake::writeChunkRecord(want, frames.string(), {1, 2, 3, 4})));
  ASSERT_EQ(flurry::bake::whyRenderAgain(want, frames.string()), "");  // the honest record
  const std::string record = flurry::bake::chunkRecordPath(frames.string(), 2, 6);
  auto honest = flurry::bake::readChunkRecord(record);
  ASSERT_TRUE(bool(honest)) << honest.error().message;
  const auto rewrite = [&](const std::function<void(flurry::bake::ChunkRecord&)>& edit) {
    flurry::bake::ChunkRecord r = *honest;
    edit(r);
    std::ofstream(record) << flurry::bake::encodeChunkRecord(r);
    return flurry::bake::whyRenderAgain(want, frames.string());
  };
  // Every entry names frame 3 (with its hash), and frames 4 and 5 are gone.
  fs::remove(frames / "frame_00004.png"), fs::remove(frames / "frame_00005.png");
  std::string why = rewrite([](flurry::bake::ChunkRecord& r) {
    for (auto& f : r.frames) f.file = r.frames[1].file, f.hash = r.frames[1].hash;
  });
  EXPECT_NE(why.find("frame 2's 'file' is 'frame_00003.png', not the render's frame_00002.png"),
            std::string::npos)
      << why;
  // Frame 5 in place of 4, each the render's name: the file beside the record must be 4's.
  why = rewrite([](flurry::bake::ChunkRecord& r) { r.frames[2].file = "frame_00005.png"; });
  EXPECT_NE(why.find("frame 4's 'file'"), std::string::npos) << why;
  // A folder or a link where a frame should be is no frame.
  std::ofstream(frames / "frame_00005.png") << "png 5";
  fs::create_directory(frames / "frame_00004.png");
  why = rewrite([](flurry::bake::ChunkRecord&) {});
  EXPECT_NE(why.find("frame_00004.png is missing or not a regular file"), std::string::npos) << why;
  fs::remove(frames / "frame_00004.png");
  fs::create_symlink(frames / "frame_00003.png", frames / "frame_00004.png");
  why = rewrite([](flurry::bake::ChunkRecord&) {});
  EXPECT_NE(why.find("frame_00004.png is missing or not a regular file"), std::string::npos) << why;
}

// The record's numbers are range-checked before they become counts or sizes (issue 29).
TEST_F(BakeCommand, AChunkRecordsNumbersAreRangeChecked) {
  const fs::path path = dir_ / "chunk_2_6.json";
  const std::string good =
      "{\"format\": \"flurry-chunk\", \"version\": 1, \"scene\": \"a.toml\", "
      "\"scene_hash\": \"0000000000000007\", \"seed\": 11, \"first\": 2, \"last\": 6, "
      "\"width\": 96, \"height\": 64, \"method\": \"rk4\", \"dt\": 0.01, \"fps\": 10, "
      "\"start\": 0.25, \"duration\": 1.2, \"frames\": []}";
  std::ofstream(path) << good;
  ASSERT_TRUE(bool(flurry::bake::readChunkRecord(path.string())));
  const struct {
    const char *from, *to, *field;
  } bad[] = {
      {"\"width\": 96", "\"width\": 4294967392", "'width' and 'height'"},
      {"\"height\": 64", "\"height\": 0", "'width' and 'height'"},
      {"\"last\": 6", "\"last\": 2", "'first', 'last'"},
      {"\"first\": 2", "\"first\": -3", "'first', 'last'"},
      {"\"seed\": 11", "\"seed\": -1", "'seed'"},
      {"\"dt\": 0.01", "\"dt\": 0", "'dt', 'fps'"},
      {"\"fps\": 10", "\"fps\": 1e999", "'fps'"},
      {"\"first\": 2", "\"first\": 2.5", "'first'"},
  };
  for (const auto& b : bad) {
    std::string text = good;
    text.replace(text.find(b.from), std::string(b.from).size(), b.to);
    std::ofstream(path) << text;
    auto r = flurry::bake::readChunkRecord(path.string());
    ASSERT_FALSE(bool(r)) << b.to;
    EXPECT_NE(r.error().text().find(path.string() + ": "), std::string::npos) << r.error().text();
    EXPECT_NE(r.error().text().find(b.field), std::string::npos) << r.error().text();
  }
}

// Every field of a manifest is checked against what it vouches for before a chunk renders from
// it (issue 29): edited, each once rendered wrong (black) frames with exit 0. Each is refused
// with exit 2 at the manifest, naming the field, before any frame (no GL is needed to see it).
TEST_F(BakeCommand, AnEditedManifestFieldIsRefusedNamingIt) {
  const std::string fountain = scene();
  const fs::path bake = dir_ / "bake";
  ASSERT_EQ(runFlurry("bake " + fountain + " --every 0.3 -q -o " + bake.string()).status, 0);
  const std::string good = read(bake / "manifest.json");
  const auto between = [&](const std::string& open, const std::string& close) {
    const auto at = good.find(open);
    return good.substr(at, good.find(close, at) - at + close.size());
  };
  const std::string bounds = between("\"bounds\": {", "]}");
  const std::string lo = between("\"lo\": [", "]"), hi = between("\"hi\": [", "]");
  const std::string hiNumbers = hi.substr(7), loNumbers = lo.substr(7);
  const struct {
    std::string from, to, field;
  } edits[] = {
      {lo, "\"lo\": [1e999, 0, 0]", "'bounds.lo' must be 3 finite numbers"},
      {hi, "\"hi\": [1e308, 1e308, 1e308]", "'bounds.hi' must be 3 finite numbers"},
      {lo, "\"lo\": [-1e308, 0, 0]", "'bounds.lo' must be 3 finite numbers"},
      {bounds, "\"bounds\": {\"lo\": [" + hiNumbers + ", \"hi\": [" + loNumbers + "}",
       "'bounds' is inverted"},
      {bounds, "\"bounds\": {\"lo\": [0, 0, 0], \"hi\": [0, 0, 0]}",
       "'camera' is not the fit of 'bounds'"},
      {bounds, "\"bounds\": null", "'camera' must be null"},
      {"\"method\": \"symplectic_euler\"", "\"method\": \"rk4\"",
       "'method' is rk4, where the header of state_000003.flck"},
      {"\"method\": \"symplectic_euler\"", "\"method\": \"leapfrog\"",
       "'method' is 'leapfrog'; it is one of"},
      {"\"dt\": 0.01", "\"dt\": 0.02", "'checkpoints[1]' is at step 25"},
      {"\"dt\": 0.01", "\"dt\": 1e-300", "'dt': duration / dt = 1.2 s / 1e-300 s"},
      {"\"frames\": 12", "\"frames\": 13", "'frames' is 13; a clip of 1.2 s at 10 frames/s has 12"},
      {"\"frames\": 12", "\"frames\": 1e300", "'frames' is missing or not a whole number"},
      {"\"every\": 0.3", "\"every\": 0.4", "'checkpoints' lists 6 checkpoints"},
      {"\"every\": 0.3", "\"every\": 1e-300", "'every' 1e-300 s takes more than 1e5"},
      {"\"fps\": 10", "\"fps\": 1e999", "'fps' is missing or not a number"},
      {"\"state_000002.flck\"", "\"state_000003.flck\"",
       "'checkpoints[2]' 'file' is 'state_000003.flck', not the bake's state_000002.flck"},
      {"\"format\": \"flurry-bake\"", "\"format\": \"flurry-chunk\"", "'format'"},
  };
  const std::string render = "render " + fountain + " --from " + bake.string() +
                             " --frame-range 4:6 -q --frames " + (dir_ / "frames").string();
  for (const auto& e : edits) {
    std::string text = good;
    ASSERT_NE(text.find(e.from), std::string::npos) << e.from;
    text.replace(text.find(e.from), e.from.size(), e.to);
    std::ofstream(bake / "manifest.json", std::ios::trunc) << text;
    auto r = runFlurry(render);
    EXPECT_EQ(r.status, 2) << e.to << ": " << r.output;
    EXPECT_NE(r.output.find((bake / "manifest.json").string() + ": " + e.field), std::string::npos)
        << e.to << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "frames" / "frame_00004.png")) << e.to;
  }
  // 'bounds' and 'camera' both null, as for a scene with a camera: this scene has none.
  std::string noBox = good;
  noBox.replace(noBox.find(bounds), bounds.size(), "\"bounds\": null");
  const auto camera = noBox.find("\"camera\": {");
  noBox.replace(camera, noBox.find("},", camera) + 1 - camera, "\"camera\": null");
  std::ofstream(bake / "manifest.json", std::ios::trunc) << noBox;
  auto r = runFlurry(render);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(
      r.output.find("manifest.json: 'bounds' is null, but " + fountain + " has no [render.camera]"),
      std::string::npos)
      << r.output;
  // A checkpoint that is a folder, or gone, is named by the manifest's entry.
  std::ofstream(bake / "manifest.json", std::ios::trunc) << good;
  fs::remove(bake / "state_000004.flck");
  fs::create_directory(bake / "state_000004.flck");
  r = runFlurry(render);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'checkpoints[4]' " + (bake / "state_000004.flck").string() +
                          " is missing or not a regular file"),
            std::string::npos)
      << r.output;
}

}  // namespace
