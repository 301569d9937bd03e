// `flurry bake` and `flurry render --from`: chunks of a clip started from baked checkpoints draw
// the full render's frames byte for byte; a bake of another scene, a checkpoint that is not the
// one baked and a missing or broken manifest are refused by name; chunk records skip a chunk
// whose frames are all there and render one again that lost or changed a frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/tiny_scenes.h"

namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string frameName(int f) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", f);
  return name;
}

class BakeRender : public flurry::test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream(dir_ / "fountain.toml") << flurry::test::kFramedFountain;
    fountain_ = (dir_ / "fountain.toml").string();
  }
  std::string fountain_;
};

// The fountain has no camera: a chunk is framed on the bake's box of the whole clip, as the
// full render is framed on its own pre-pass. Chunk 0:5 starts at the prewarm's checkpoint (step
// 25), chunk 5:12 steps on from the one at 0.6 s to frame 5's 0.75 s, on 2 threads.
TEST_F(BakeRender, ChunksFromABakeAreTheFullRendersFramesByteForByte) {
  ASSERT_EQ(runFlurry("render " + fountain_ + " -q --frames " + (dir_ / "full").string()).status,
            0);
  auto baked = runFlurry("bake " + fountain_ + " --every 0.3 -q -o " + (dir_ / "bake").string());
  ASSERT_EQ(baked.status, 0) << baked.output;
  const std::string from =
      " --from " + (dir_ / "bake").string() + " -q --frames " + (dir_ / "chunks").string();
  auto a = runFlurry("render " + fountain_ + " --frame-range 0:5" + from);
  ASSERT_EQ(a.status, 0) << a.output;
  auto b = runFlurry("render " + fountain_ + " --frame-range 5:12 --threads 2" + from);
  ASSERT_EQ(b.status, 0) << b.output;
  for (int f = 0; f < 12; ++f) {
    ASSERT_TRUE(fs::exists(dir_ / "chunks" / frameName(f))) << f;
    EXPECT_EQ(bytes(dir_ / "full" / frameName(f)), bytes(dir_ / "chunks" / frameName(f))) << f;
  }
  // Without the bake's box a chunk would be framed on its own start (the loader's fit).
  auto mid =
      runFlurry("render " + fountain_ + " --frame-range 8:9 --from " + (dir_ / "bake").string() +
                " -q --width 128 --frames " + (dir_ / "wide").string());
  ASSERT_EQ(mid.status, 0) << mid.output;
  ASSERT_EQ(runFlurry("render " + fountain_ + " --frame-range 8:9 -q --width 128 --frames " +
                      (dir_ / "wide-full").string())
                .status,
            0);
  EXPECT_EQ(bytes(dir_ / "wide" / frameName(8)), bytes(dir_ / "wide-full" / frameName(8)));
}

// A scene with a camera and [[trail]]s (their samples are in the state, so in the checkpoint).
TEST_F(BakeRender, TrailsResumeFromACheckpointExactly) {
  const std::string trail = std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/trail.toml";
  ASSERT_EQ(
      runFlurry("render " + trail + " -q --frame-range 10:20 --frames " + (dir_ / "full").string())
          .status,
      0);
  ASSERT_EQ(runFlurry("bake " + trail + " --every 0.25 -q -o " + (dir_ / "bake").string()).status,
            0);
  auto r = runFlurry("render " + trail + " --frame-range 10:20 --from " + (dir_ / "bake").string() +
                     " -q --frames " + (dir_ / "chunk").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (int f = 10; f < 20; ++f)
    EXPECT_EQ(bytes(dir_ / "full" / frameName(f)), bytes(dir_ / "chunk" / frameName(f))) << f;
}

TEST_F(BakeRender, ABakeOfAnotherSceneOrAFileNotBakedIsRefusedByName) {
  const fs::path bake = dir_ / "bake";
  ASSERT_EQ(runFlurry("bake " + fountain_ + " --every 0.3 -q -o " + bake.string()).status, 0);
  const std::string out = " -q --frame-range 6:8 --frames " + (dir_ / "never").string();
  const std::string from = " --from " + bake.string() + out;
  // No manifest.
  auto r = runFlurry("render " + fountain_ + " --from " + (dir_ / "nothing").string() + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir_ / "nothing/manifest.json").string()), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("flurry bake"), std::string::npos) << r.output;
  // Another scene, or this one changed since the bake.
  const std::string trail = std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/trail.toml";
  r = runFlurry("render " + trail + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("manifest.json: 'scene_hash'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("another scene"), std::string::npos) << r.output;
  std::ofstream(fountain_, std::ios::app) << "# an edit\n";
  r = runFlurry("render " + fountain_ + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'scene_hash'"), std::string::npos) << r.output;
  ASSERT_EQ(runFlurry("bake " + fountain_ + " --every 0.3 -q -o " + bake.string()).status, 0);
  // Frame 6 (0.85 s) starts from state_000003.flck (0.6 s): a valid checkpoint of another time
  // in its place does not hash as the manifest says; a byte flipped fails its checksum.
  fs::copy_file(bake / "state_000002.flck", bake / "state_000003.flck",
                fs::copy_options::overwrite_existing);
  r = runFlurry("render " + fountain_ + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("state_000003.flck: state hash"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not the one baked"), std::string::npos) << r.output;
  std::string flipped = bytes(bake / "state_000001.flck");
  flipped[flipped.size() / 2] ^= 1;
  std::ofstream(bake / "state_000003.flck", std::ios::binary) << flipped;
  r = runFlurry("render " + fountain_ + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("state_000003.flck: "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(BakeRender, ABrokenManifestOrAnOptionTheBakeFixedIsRefusedByName) {
  const fs::path bake = dir_ / "bake";
  ASSERT_EQ(runFlurry("bake " + fountain_ + " --every 0.3 -q -o " + bake.string()).status, 0);
  const std::string from = " --from " + bake.string() + " -q --frames " + (dir_ / "never").string();
  for (const char* bad : {" --seed 3", " --method rk4", " --dt 0.02", " --prewarm 0",
                          " --load-state x.flck", " --compare euler,rk4"}) {
    auto r = runFlurry("render " + fountain_ + bad + from);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    const std::string option = std::string(bad).substr(1, std::string(bad).find(' ', 1) - 1);
    EXPECT_NE(r.output.find("--from and " + option), std::string::npos) << bad << ": " << r.output;
  }
  auto r = runFlurry("render " + fountain_ + " --from " + bake.string() + " -q -o " +
                     (dir_ / "still.png").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("a still"), std::string::npos) << r.output;
  r = runFlurry("render " + fountain_ + " --fps 20" + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("10 frames/s"), std::string::npos) << r.output;
  const std::string good = bytes(bake / "manifest.json");
  std::ofstream(bake / "manifest.json") << good.substr(0, good.size() / 2);
  r = runFlurry("render " + fountain_ + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("manifest.json: not valid JSON"), std::string::npos) << r.output;
  std::string noDt = good;
  noDt.replace(noDt.find("\"dt\""), 4, "\"dT\"");
  std::ofstream(bake / "manifest.json") << noDt;
  r = runFlurry("render " + fountain_ + from);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("manifest.json: 'dt' is missing or not a number"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

// A chunk record lists each frame's file, the hash of its bytes and the simulation's state hash
// (the same from a bake as from t = 0). Run again: an intact chunk is skipped without touching
// a frame; one frame deleted or changed, the chunk is rendered again, to the same bytes.
TEST_F(BakeRender, ChunkRecordsSkipIntactChunksAndRenderBrokenOnesAgain) {
  const fs::path frames = dir_ / "f";
  const std::string chunk = "render " + fountain_ + " --frame-range 2:6 -q --frames ";
  ASSERT_EQ(runFlurry(chunk + frames.string()).status, 0);
  const std::string record = bytes(frames / "chunk_2_6.json");
  for (const char* key : {"\"scene_hash\": \"", "\"seed\": 11", "\"first\": 2", "\"last\": 6",
                          "\"file\": \"frame_00005.png\"", "\"hash\": \"", "\"state_hash\": \""})
    EXPECT_NE(record.find(key), std::string::npos) << key << " in " << record;
  EXPECT_EQ(record.find("frame_00006.png"), std::string::npos) << record;
  ASSERT_EQ(
      runFlurry("bake " + fountain_ + " --every 0.3 -q -o " + (dir_ / "bake").string()).status, 0);
  ASSERT_EQ(runFlurry(chunk + (dir_ / "g").string() + " --from " + (dir_ / "bake").string()).status,
            0);
  EXPECT_EQ(bytes(dir_ / "g/chunk_2_6.json"), record);  // the same frames, the same states
  std::vector<std::string> original;
  for (int f = 2; f < 6; ++f) original.push_back(bytes(frames / frameName(f)));
  const auto written = fs::last_write_time(frames / frameName(3));
  auto r = runFlurry(chunk + frames.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frames 2..5 already rendered (hashes match); skipped"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(fs::last_write_time(frames / frameName(3)), written);
  fs::remove(frames / frameName(3));
  std::ofstream(frames / frameName(4), std::ios::binary) << "not the frame";
  r = runFlurry(chunk + frames.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("skipped"), std::string::npos) << r.output;
  for (int f = 2; f < 6; ++f) EXPECT_EQ(bytes(frames / frameName(f)), original[f - 2]) << f;
  EXPECT_EQ(bytes(frames / "chunk_2_6.json"), record);
  // Another range is another chunk: rendered, with its own record.
  r = runFlurry(chunk.substr(0, chunk.find("2:6")) + "2:5 -q --frames " + frames.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(frames / "chunk_2_5.json"));
  // The same range of another clip (other frame times) is not the recorded chunk.
  r = runFlurry(chunk + frames.string() + " --fps 20");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_NE(bytes(frames / "chunk_2_6.json").find("\"fps\": 20"), std::string::npos);
}

}  // namespace
