// writeSampleBag: samples -> a recorded-layout bag -> ingestBags gives them back exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/sample_bag_writer.h"

namespace ftncfm::ingest {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kStateNames = {"x", "y", "gripper"};

// A sample whose every pixel, state and action entry differs from its neighbours'.
Sample sampleOf(size_t k, const std::string& task, int width, int height) {
  Sample s;
  s.task = task;
  s.obs.instruction = "do " + task + " now";
  s.obs.image.width = width;
  s.obs.image.height = height;
  for (int i = 0; i < width * height * 3; ++i) {
    s.obs.image.rgb.push_back(static_cast<uint8_t>((i * 37 + k * 11) % 256));
  }
  s.obs.state = {0.125f * k, -1.0f / 3.0f + k, 1e-7f * k};
  s.action = {0.5f - k, 1.0f / 7.0f, -2.25f * k, 3.0e5f};
  return s;
}

IngestParams markersParams(const std::string& bag, int width, int height) {
  IngestParams params;
  params.bag_paths = {bag};
  params.segmentation = Segmentation::kMarkers;
  params.image_width = width;  // the samples' own size: no resize
  params.image_height = height;
  params.joint_names = kStateNames;
  params.action_names = {"a", "b", "c", "d"};
  return params;
}

TEST(SampleBagWriter, IngestGivesTheSamplesBackExactly) {
  test::TempDir dir("ingest_sample_bag", test::TempDir::kPerTest);
  std::vector<Sample> samples;
  for (size_t k = 0; k < 5; ++k) samples.push_back(sampleOf(k, k < 3 ? "push" : "lift", 6, 4));
  const std::string path = dir.file("out/set.bag");
  writeSampleBag(path, samples, kStateNames);
  for (const auto& entry : fs::directory_iterator(dir.file("out"))) {
    EXPECT_EQ(entry.path().filename().string(), "set.bag") << "left behind";
  }
  const IngestResult result = ingestBags(markersParams(path, 6, 4));
  EXPECT_TRUE(result.report.skipped.empty());
  EXPECT_EQ(result.report.episodes_kept, 5u);
  const Dataset& data = result.dataset;
  EXPECT_EQ(data.state_names, kStateNames);
  ASSERT_EQ(data.samples.size(), 5u);
  std::map<std::string, const Sample*> by_id;
  for (const Sample& s : data.samples) by_id[s.id.str()] = &s;
  for (size_t k = 0; k < samples.size(); ++k) {
    const std::string id = "set/" + std::to_string(k) + "/0";
    ASSERT_EQ(by_id.count(id), 1u) << id;
    const Sample& got = *by_id.at(id);
    EXPECT_EQ(got.task, samples[k].task);
    EXPECT_EQ(got.obs.instruction, samples[k].obs.instruction);
    EXPECT_EQ(got.obs.image.width, 6);
    EXPECT_EQ(got.obs.image.height, 4);
    EXPECT_EQ(got.obs.image.rgb, samples[k].obs.image.rgb);
    EXPECT_EQ(got.obs.state, samples[k].obs.state);
    EXPECT_EQ(got.action, samples[k].action);
    EXPECT_FALSE(got.rebuildable);
  }
  // A second write replaces the bag whole.
  writeSampleBag(path, {samples[4]}, kStateNames, SampleBagOptions{2.0, 0.5, "lz4", "/test"});
  EXPECT_EQ(ingestBags(markersParams(path, 6, 4)).dataset.samples.size(), 1u);
}

TEST(SampleBagWriter, BadInputsAreRefusedAndLeaveNoFile) {
  test::TempDir dir("ingest_sample_bag_bad", test::TempDir::kPerTest);
  const std::string path = dir.file("bad.bag");
  const Sample good = sampleOf(0, "push", 2, 2);
  EXPECT_THROW(writeSampleBag(path, {}, kStateNames), std::invalid_argument);
  Sample s = good;
  s.obs.state.pop_back();
  EXPECT_THROW(writeSampleBag(path, {good, s}, kStateNames), std::invalid_argument);
  s = good;
  s.task.clear();
  EXPECT_THROW(writeSampleBag(path, {s}, kStateNames), std::invalid_argument);
  s = good;
  s.obs.instruction.clear();
  EXPECT_THROW(writeSampleBag(path, {s}, kStateNames), std::invalid_argument);
  s = good;
  s.obs.image.rgb.pop_back();
  EXPECT_THROW(writeSampleBag(path, {s}, kStateNames), std::invalid_argument);
  SampleBagOptions zip;
  zip.compression = "zip";
  EXPECT_THROW(writeSampleBag(path, {good}, kStateNames, zip), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace ftncfm::ingest
