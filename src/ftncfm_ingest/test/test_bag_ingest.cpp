// Ingest of real rosbag files that each test writes itself (SyntheticBagWriter).
#include <console_bridge/console.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace ftncfm::ingest {
namespace {

namespace fs = std::filesystem;

class BagIngestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    params_.image_width = 4;
    params_.image_height = 3;
    params_.action_names = {"vx", "vy", "vz", "gripper"};
  }

  std::string bag(const std::string& name, const std::vector<SyntheticEpisode>& episodes,
                  const std::string& compression = "none") {
    const std::string path = (dir_ / (name + ".bag")).string();
    SyntheticBagWriter writer(path, compression);
    for (const auto& e : episodes) writer.write(e);
    writer.close();
    params_.bag_paths.push_back(path);
    return path;
  }
  // The IngestError text of an ingest that must fail.
  std::string ingestError() {
    try {
      ingestBags(params_);
    } catch (const IngestError& e) {
      return e.what();
    }
    ADD_FAILURE() << "ingest did not fail";
    return "";
  }

  test::TempDir tmp_{"ingest_test", test::TempDir::kPerTest};
  fs::path dir_ = tmp_.path();
  IngestParams params_;
};

void expectColor(const Image& im, uint32_t step, int tolerance, const std::string& what) {
  uint8_t rgb[3];
  syntheticColor(step, rgb);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(im.pixel(im.width / 2, im.height / 2)[c], rgb[c], tolerance)
        << what << " step " << step << " channel " << c;
  }
}

TEST_F(BagIngestTest, OneBagIsOneEpisode) {
  SyntheticEpisode e;
  e.steps = 5;
  e.instruction = "  Push the red cube LEFT of the bowl. ";
  bag("demo_a", {e});
  const IngestResult r = ingestBags(params_);
  const Dataset& d = r.dataset;
  ASSERT_EQ(d.samples.size(), 5u);
  EXPECT_EQ(d.state_names, (std::vector<std::string>{"j0", "j1"}));
  EXPECT_EQ(d.action_names, params_.action_names);
  EXPECT_EQ(d.control_rate_hz, 10.0);
  EXPECT_TRUE(d.scene_specs.empty());
  for (uint32_t k = 0; k < 5; ++k) {
    const Sample& s = d.samples[k];
    EXPECT_EQ(s.id, (SampleId{"demo_a", 0, k}));
    EXPECT_EQ(s.task, "push the red cube left of the bowl");
    EXPECT_EQ(s.obs.instruction, "Push the red cube LEFT of the bowl.");
    EXPECT_EQ(s.obs.image.width, 4);
    EXPECT_EQ(s.obs.image.height, 3);
    expectColor(s.obs.image, k, 0, "rgb8");
    ASSERT_EQ(s.obs.state.size(), 2u);
    EXPECT_FLOAT_EQ(s.obs.state[1], static_cast<float>(syntheticJoint(1, k)));
    EXPECT_EQ(s.action, syntheticAction(k));
    EXPECT_FALSE(s.rebuildable);
  }
  EXPECT_EQ(r.report.episodes_read, 1u);
  EXPECT_EQ(r.report.episodes_kept, 1u);
  EXPECT_EQ(r.report.samples, 5u);
  EXPECT_EQ(r.report.steps_unsynced, 0u);
  EXPECT_EQ(d.train_indices.size(), 5u);  // one episode: nothing to hold out
}

TEST_F(BagIngestTest, MultiBagDatasetWithTasksSplitsWholeEpisodes) {
  for (int i = 0; i < 6; ++i) {
    SyntheticEpisode e;
    e.task = i < 4 ? "push" : "pick";
    e.instruction = i < 4 ? "push it" : "pick it";
    e.scene_spec = R"({"seed": )" + std::to_string(i) + "}";
    bag("bag" + std::to_string(i), {e});
  }
  params_.validation_fraction = 0.25;
  params_.seed = 3;
  size_t calls = 0;
  IngestProgress last;
  const IngestResult r = ingestBags(params_, [&](const IngestProgress& p) {
    ++calls;
    last = p;
  });
  const Dataset& d = r.dataset;
  EXPECT_EQ(d.samples.size(), 24u);
  EXPECT_EQ(d.scene_specs.size(), 6u);
  EXPECT_EQ(d.scene_specs.at("bag4/0"), R"({"seed": 4})");
  std::map<std::string, std::set<std::string>> val;
  for (size_t i : d.validation_indices) val[d.samples[i].task].insert(d.samples[i].id.bag);
  EXPECT_EQ(val["push"].size(), 1u);
  EXPECT_EQ(val["pick"].size(), 1u);
  EXPECT_EQ(d.validation_indices.size(), 8u);
  for (const auto& s : d.samples) EXPECT_TRUE(s.rebuildable);
  EXPECT_GE(calls, 6u);
  EXPECT_EQ(last.bags_done, 6u);
  EXPECT_EQ(last.bytes_done, last.bytes_total);
  EXPECT_EQ(last.samples, 24u);
  EXPECT_EQ(ingestBags(params_).dataset.validation_indices, d.validation_indices);
  // The cache of an ingested data set round-trips to the same id.
  const std::string cache = (dir_ / "cache.ftds").string();
  const std::string id = saveDatasetCache(d, cache);
  EXPECT_EQ(datasetId(loadDatasetCache(cache)), id);
}

TEST_F(BagIngestTest, CompressedBagsGiveTheSameData) {
  SyntheticEpisode e;
  e.steps = 6;
  bag("plain", {e});
  const std::string plain_id = datasetId(ingestBags(params_).dataset);
  for (const std::string compression : {"bz2", "lz4"}) {
    params_.bag_paths.clear();
    const Dataset d = ingestBags([&] {
                        bag("plain", {e}, compression);  // same basename: same ids
                        return params_;
                      }())
                          .dataset;
    EXPECT_EQ(d.samples.size(), 6u) << compression;
    EXPECT_EQ(datasetId(d), plain_id) << compression;
  }
}

TEST_F(BagIngestTest, DecodesCompressedAndRawEncodings) {
  struct Case {
    std::string encoding, format;
    int tolerance;
  };
  const std::vector<Case> cases = {{"rgb8", "rgb8; jpeg compressed bgr8", 4},
                                   {"rgb8", "rgb8; png compressed bgr8", 0},
                                   {"bgr8", "bgr8; jpeg compressed bgr8", 4},
                                   {"rgb8", "rgb8; png compressed rgb8", 0},
                                   {"bgr8", "", 0}};
  for (const auto& c : cases) {
    params_.bag_paths.clear();
    SyntheticEpisode e;
    e.encoding = c.encoding;
    e.compressed_format = c.format;
    bag("img", {e});
    const Dataset d = ingestBags(params_).dataset;
    ASSERT_EQ(d.samples.size(), 4u) << c.format;
    for (const auto& s : d.samples) expectColor(s.obs.image, s.id.step, c.tolerance, c.format);
  }
  // mono8: every channel is the gray value.
  params_.bag_paths.clear();
  SyntheticEpisode mono;
  mono.encoding = "mono8";
  bag("mono", {mono});
  const Dataset d = ingestBags(params_).dataset;
  for (const auto& s : d.samples) {
    uint8_t rgb[3];
    syntheticColor(s.id.step, rgb);
    const double gray = 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2];
    EXPECT_NEAR(s.obs.image.rgb[0], gray, 1.0);
    EXPECT_EQ(s.obs.image.rgb[0], s.obs.image.rgb[2]);
  }
}

// Regression (issue 15): a depth camera's "16UC1; png compressed" stream was ingested as a
// near-black colour image with exit 0; it is refused, naming the bag, topic and what it is.
TEST_F(BagIngestTest, ADepthCameraStreamIsRefusedNotIngestedAsBlack) {
  SyntheticEpisode e;
  e.compressed_format = "16UC1; png compressed";
  bag("depth", {e});
  const std::string why = ingestError();
  EXPECT_NE(why.find("holds a depth or measurement image (16UC1)"), std::string::npos) << why;
  EXPECT_NE(why.find("depth.bag"), std::string::npos) << why;
  EXPECT_NE(why.find(bag_layout::kCompressedImageTopic), std::string::npos) << why;
}

TEST_F(BagIngestTest, MergesJointStatePublishersByName) {
  SyntheticEpisode e;
  e.joint_topics = {{"/arm/joint_states", {"shoulder", "elbow"}},
                    {"/gripper/joint_states", {"finger"}}};
  bag("arm", {e});
  params_.joint_state_topics = {"/arm/joint_states", "/gripper/joint_states"};
  params_.joint_names = {"finger", "shoulder"};  // selected by name, across topics
  const Dataset d = ingestBags(params_).dataset;
  ASSERT_EQ(d.samples.size(), 4u);
  EXPECT_EQ(d.state_names, params_.joint_names);
  for (const auto& s : d.samples) {
    EXPECT_FLOAT_EQ(s.obs.state[0], static_cast<float>(syntheticJoint(2, s.id.step)));
    EXPECT_FLOAT_EQ(s.obs.state[1], static_cast<float>(syntheticJoint(0, s.id.step)));
  }
  params_.joint_names = {};
  EXPECT_EQ(ingestBags(params_).dataset.state_names,
            (std::vector<std::string>{"shoulder", "elbow", "finger"}));
  params_.joint_names = {"finger", "wrist"};
  EXPECT_NE(ingestError().find("joint 'wrist'"), std::string::npos);
  params_.joint_names = {};
  params_.joint_state_topics = {"/arm/joint_states", "/missing/joint_states"};
  const std::string missing = ingestError();
  EXPECT_NE(missing.find("topic '/missing/joint_states'"), std::string::npos) << missing;
}

TEST_F(BagIngestTest, DerivesActionsWhenThereIsNoActionTopic) {
  SyntheticEpisode e;
  e.steps = 5;
  e.action = false;
  bag("noaction", {e});
  EXPECT_NE(ingestError().find("missing topic"), std::string::npos);
  params_.action_names = {};
  for (const ActionSource source : {ActionSource::kDeriveFromState, ActionSource::kAuto}) {
    params_.action_source = source;
    params_.derived_action_joints = {"j1"};
    const Dataset d = ingestBags(params_).dataset;
    ASSERT_EQ(d.samples.size(), 4u);  // the last step has no next state
    EXPECT_EQ(d.action_names, (std::vector<std::string>{"j1_velocity"}));
    for (const auto& s : d.samples) {
      const double expected =
          (syntheticJoint(1, s.id.step + 1) - syntheticJoint(1, s.id.step)) * 10;
      EXPECT_NEAR(s.action[0], expected, 1e-4);
    }
  }
}

TEST_F(BagIngestTest, MarkersSplitABagAndDropFailures) {
  std::vector<SyntheticEpisode> episodes(3);
  for (uint32_t i = 0; i < 3; ++i) {
    episodes[i].index = 10 + i;
    episodes[i].markers = true;
    episodes[i].start_s = 1.0 + 2.0 * i;
    episodes[i].instruction = "instruction " + std::to_string(i);
    episodes[i].success = i != 1;
  }
  bag("multi", episodes);
  params_.segmentation = Segmentation::kMarkers;
  IngestResult r = ingestBags(params_);
  EXPECT_EQ(r.report.episodes_read, 3u);
  EXPECT_EQ(r.report.dropped_failures.size(), 1u);
  ASSERT_EQ(r.dataset.samples.size(), 8u);
  EXPECT_EQ(r.dataset.samples.front().id, (SampleId{"multi", 10, 0}));
  EXPECT_EQ(r.dataset.samples.back().id, (SampleId{"multi", 12, 3}));
  EXPECT_EQ(r.dataset.samples.back().obs.instruction, "instruction 2");
  params_.drop_failed_episodes = false;
  EXPECT_EQ(ingestBags(params_).dataset.samples.size(), 12u);
  // One bag = one episode would see the instruction change: a clear error, not mixed data.
  params_.segmentation = Segmentation::kPerBag;
  EXPECT_NE(ingestError().find("instruction changes within the episode"), std::string::npos);
}

TEST_F(BagIngestTest, TimeGapSplitsEpisodes) {
  std::vector<SyntheticEpisode> episodes(2);
  episodes[1].start_s = 5.0;
  episodes[1].instruction = "pick the ball";
  bag("gaps", episodes);
  params_.segmentation = Segmentation::kTimeGap;
  params_.episode_gap_s = 1.0;
  const IngestResult r = ingestBags(params_);
  ASSERT_EQ(r.dataset.samples.size(), 8u);
  EXPECT_EQ(r.dataset.samples[4].id, (SampleId{"gaps", 1, 0}));
  EXPECT_EQ(r.dataset.samples[4].task, "pick the ball");
  params_.episode_gap_s = 10.0;
  EXPECT_NE(ingestError().find("changes within the episode"), std::string::npos);
}

TEST_F(BagIngestTest, TaskSources) {
  SyntheticEpisode e;
  e.task = "from_topic";
  e.instruction = "Pick The Ball";
  bag("t", {e});
  EXPECT_EQ(ingestBags(params_).dataset.samples[0].task, "from_topic");
  params_.task_source = TaskSource::kInstruction;
  EXPECT_EQ(ingestBags(params_).dataset.samples[0].task, "pick the ball");
  const std::string mapping = (dir_ / "tasks.json").string();
  std::ofstream(mapping) << R"({"pick the ball.": "pick"})";
  params_.task_source = TaskSource::kMapping;
  params_.task_mapping_file = mapping;
  EXPECT_EQ(ingestBags(params_).dataset.samples[0].task, "pick");
  std::ofstream(mapping) << R"({"other": "x"})";
  EXPECT_NE(ingestError().find("is not in task mapping file"), std::string::npos);
}

TEST_F(BagIngestTest, InvalidSceneSpecIsAWarning) {
  SyntheticEpisode e;
  e.scene_spec = "{not json";
  bag("scene", {e});
  const IngestResult r = ingestBags(params_);
  EXPECT_FALSE(r.dataset.samples[0].rebuildable);
  EXPECT_TRUE(r.dataset.scene_specs.empty());
  ASSERT_EQ(r.report.warnings.size(), 1u);
  EXPECT_NE(r.report.warnings[0].find("not valid JSON"), std::string::npos);
}

void expectPose(const ObjectPose& actual, const ObjectPose& expected, const std::string& what) {
  EXPECT_EQ(actual.name, expected.name) << what;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(actual.pos[k], expected.pos[k], 1e-9) << what;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(actual.quat[k], expected.quat[k], 1e-9) << what;
}

TEST_F(BagIngestTest, SceneStateHoldsTheRecordedPosesAndJointsOfEachStep) {
  SyntheticEpisode e;
  e.steps = 5;
  // Written unsorted, with a frame below an object that is not an object itself.
  e.tf_objects = {"red_cube", "blue_bowl"};
  e.tf_nested_child = "red_cube_marker";
  bag("with_tf", {e});
  const Dataset d = ingestBags(params_).dataset;
  ASSERT_EQ(d.samples.size(), 5u);
  for (uint32_t k = 0; k < 5; ++k) {
    const SceneState& state = d.samples[k].scene_state;
    const std::string what = "step " + std::to_string(k);
    ASSERT_EQ(state.objects.size(), 2u) << what;
    expectPose(state.objects[0], syntheticObjectPose("blue_bowl", 1, k), what);
    expectPose(state.objects[1], syntheticObjectPose("red_cube", 0, k), what);
    ASSERT_EQ(state.joint_positions.size(), 2u);
    for (size_t j = 0; j < 2; ++j) {
      EXPECT_NEAR(state.joint_positions[j], syntheticJoint(j, k), 1e-12) << what;
      EXPECT_EQ(static_cast<float>(state.joint_positions[j]), d.samples[k].obs.state[j]) << what;
    }
  }
  // The cache keeps it.
  const std::string cache = (dir_ / "cache.ftds").string();
  const Dataset loaded = loadDatasetCache((saveDatasetCache(d, cache), cache));
  ASSERT_EQ(loaded.samples.size(), 5u);
  expectPose(loaded.samples[3].scene_state.objects[1], syntheticObjectPose("red_cube", 0, 3),
             "cached");
  EXPECT_EQ(loaded.samples[3].scene_state.joint_positions,
            d.samples[3].scene_state.joint_positions);
}

TEST_F(BagIngestTest, SceneStateInterpolatesBetweenTfStampsAndHoldsTheEndsWithinTolerance) {
  SyntheticEpisode e;
  e.steps = 6;
  e.tf_objects = {"red_cube"};
  e.tf_first_step = 1;
  e.tf_every = 2;  // poses at steps 1, 3, 5: steps 2 and 4 lie between stamps, 0 before the first
  bag("sparse_tf", {e});
  params_.sync_tolerance_s = 0.15;  // the grid reaches 1.6 s, 0.1 s after the last stamp
  const Dataset d = ingestBags(params_).dataset;
  ASSERT_EQ(d.samples.size(), 7u);
  for (uint32_t k = 1; k <= 5; ++k) {
    expectPose(d.samples[k].scene_state.objects.at(0), syntheticObjectPose("red_cube", 0, k),
               "step " + std::to_string(k));
  }
  expectPose(d.samples[0].scene_state.objects.at(0), syntheticObjectPose("red_cube", 0, 1),
             "step 0 (the first pose, 0.1 s later)");
  expectPose(d.samples[6].scene_state.objects.at(0), syntheticObjectPose("red_cube", 0, 5),
             "step 6 (the last pose, 0.1 s earlier)");
  // Beyond the tolerance the end is not held: the episode is bad, located at step 0.
  params_.sync_tolerance_s = 0.05;
  try {
    ingestBags(params_);
    ADD_FAILURE() << "no error";
  } catch (const IngestError& error) {
    EXPECT_EQ(error.topic(), "/tf");
    EXPECT_NEAR(error.time(), 1.0, 1e-6) << error.what();
    EXPECT_NE(std::string(error.what()).find("episode 0: no pose of 'red_cube'"), std::string::npos)
        << error.what();
  }
}

TEST_F(BagIngestTest, WithoutTfTheSceneStatesAreEmpty) {
  SyntheticEpisode plain;
  bag("no_tf", {plain});
  for (const Sample& s : ingestBags(params_).dataset.samples) EXPECT_TRUE(s.scene_state.empty());
  // A recorded /tf is ignored when tf_topic is off.
  params_.bag_paths.clear();
  SyntheticEpisode with_tf;
  with_tf.tf_objects = {"red_cube"};
  bag("with_tf", {with_tf});
  EXPECT_FALSE(ingestBags(params_).dataset.samples.front().scene_state.empty());
  params_.tf_topic = "";
  for (const Sample& s : ingestBags(params_).dataset.samples) EXPECT_TRUE(s.scene_state.empty());
}

// Bad input: each fault fails with a located error, or is skipped and reported.
struct Fault {
  std::string name;
  std::function<void(SyntheticEpisode&)> apply;
  std::string topic, message;
};

TEST_F(BagIngestTest, BadEpisodesFailOrAreSkipped) {
  const std::vector<Fault> faults = {
      {"nan_state", [](SyntheticEpisode& e) { e.nan_state_step = 2; }, "/joint_states",
       "NaN position of joint 'j0'"},
      {"inf_action", [](SyntheticEpisode& e) { e.inf_action_step = 1; }, "/action",
       "Inf in action entry 1"},
      {"short_image", [](SyntheticEpisode& e) { e.short_image_step = 3; }, "/camera/image_raw",
       "image data is 143 bytes, but 8x6 rgb8"},
      {"unknown_encoding", [](SyntheticEpisode& e) { e.unknown_encoding_step = 0; },
       "/camera/image_raw", "unsupported image encoding 'yuv422'"},
      {"backwards", [](SyntheticEpisode& e) { e.backwards_stamp_step = 2; }, "/joint_states",
       "timestamps go backwards"},
      {"no_instruction", [](SyntheticEpisode& e) { e.instruction = ""; }, "/instruction",
       "has no instruction"},
      // A damaged length field: named and skipped like any bad episode, not a bad_alloc.
      {"corrupt_length", [](SyntheticEpisode& e) { e.corrupt_length_step = 2; }, "/joint_states",
       "episode 1: corrupt sensor_msgs/JointState message (76 bytes): name of 1073741824 strings "
       "cannot fit in the 56 bytes that remain"},
      // An object whose pose starts on /tf after the episode does: step 0 has none.
      {"pose_missing",
       [](SyntheticEpisode& e) {
         e.tf_objects = {"red_cube"};
         e.tf_first_step = 2;
       },
       "/tf", "episode 1: no pose of 'red_cube' in frame 'world' at 3.000000 s"},
  };
  for (const auto& fault : faults) {
    params_.bag_paths.clear();
    params_.on_bad_episode = OnBadEpisode::kFail;
    // Two good episodes around a bad one, all in one bag split by markers.
    std::vector<SyntheticEpisode> episodes(3);
    for (uint32_t i = 0; i < 3; ++i) {
      episodes[i].index = i;
      episodes[i].markers = true;
      episodes[i].start_s = 1.0 + 2.0 * i;
      // Every episode has an instruction topic message except the faulty one.
      episodes[i].instruction = "push";
    }
    fault.apply(episodes[1]);
    const std::string path = bag(fault.name, episodes);
    params_.segmentation = Segmentation::kMarkers;
    try {
      ingestBags(params_);
      ADD_FAILURE() << fault.name << ": no error";
    } catch (const IngestError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(fault.message), std::string::npos) << fault.name << ": " << what;
      EXPECT_EQ(e.topic(), fault.topic) << fault.name << ": " << what;
      EXPECT_EQ(e.bag(), path) << fault.name;
      EXPECT_GE(e.time(), 3.0) << fault.name << ": " << what;  // inside episode 1
      EXPECT_LT(e.time(), 5.0) << fault.name << ": " << what;
    }
    params_.on_bad_episode = OnBadEpisode::kSkip;
    const IngestResult r = ingestBags(params_);
    EXPECT_EQ(r.dataset.samples.size(), 8u) << fault.name;
    ASSERT_EQ(r.report.skipped.size(), 1u) << fault.name;
    EXPECT_EQ(r.report.skipped[0].episode, "1");
    EXPECT_NE(r.report.skipped[0].reason.find(fault.message), std::string::npos)
        << r.report.skipped[0].reason;
    for (const auto& s : r.dataset.samples) EXPECT_NE(s.id.episode, 1u);
  }
}

TEST_F(BagIngestTest, MissingEpisodeEndIsBad) {
  SyntheticEpisode e;
  e.markers = true;
  e.end_marker = false;
  bag("open_end", {e});
  params_.segmentation = Segmentation::kMarkers;
  EXPECT_NE(ingestError().find("no end marker"), std::string::npos);
}

TEST_F(BagIngestTest, BadBagsFailOrAreSkipped) {
  const std::string good = bag("good", {SyntheticEpisode{}});
  params_.bag_paths.push_back((dir_ / "absent.bag").string());
  std::string error = ingestError();
  EXPECT_NE(error.find("absent.bag"), std::string::npos) << error;
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;

  params_.bag_paths = {good};
  const std::string empty = bag("empty", {});
  EXPECT_NE(ingestError().find("the bag is empty"), std::string::npos);

  // A bag whose header says it has no index (the recorder died before close).
  params_.bag_paths = {good};
  SyntheticEpisode long_episode;
  long_episode.steps = 40;
  const std::string unindexed = bag("unindexed", {long_episode});
  std::string bytes;
  {
    std::ifstream in(unindexed, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t pos = bytes.find("index_pos=");
  ASSERT_NE(pos, std::string::npos);
  std::string patched = bytes;
  for (int i = 0; i < 8; ++i) patched[pos + 10 + i] = 0;
  std::ofstream(unindexed, std::ios::binary | std::ios::trunc) << patched;
  error = ingestError();
  EXPECT_NE(error.find("cannot read the bag"), std::string::npos) << error;
  EXPECT_NE(error.find("unindexed.bag"), std::string::npos) << error;

  // Truncated: the tail with the index (and part of the data) is gone.
  params_.bag_paths = {good};
  const std::string truncated = bag("truncated", {long_episode});
  fs::resize_file(truncated, fs::file_size(truncated) * 2 / 3);
  error = ingestError();
  EXPECT_NE(error.find("cannot read the bag"), std::string::npos) << error;

  // Missing topic.
  params_.bag_paths = {good};
  params_.instruction_topic = "/language";
  EXPECT_NE(ingestError().find("topic '/language': missing topic"), std::string::npos);
  params_.instruction_topic = "/instruction";

  // With skip, bad bags are reported and the good one is kept.
  params_.bag_paths = {good, empty, unindexed, truncated};
  params_.on_bad_episode = OnBadEpisode::kSkip;
  const IngestResult r = ingestBags(params_);
  EXPECT_EQ(r.dataset.samples.size(), 4u);
  ASSERT_EQ(r.report.skipped.size(), 3u);
  EXPECT_EQ(r.report.skipped[0].bag, "empty");
  EXPECT_EQ(r.report.skipped[0].episode, "*");
  // Nothing usable at all is still an error: it counts the bags it read and gives every reason
  // (it said "0 bags, 0 MB in 0 s" and the first reason only).
  params_.bag_paths = {empty, unindexed};
  error = ingestError();
  EXPECT_EQ(error.rfind("no samples: 2 bags, 0 episodes (0 kept, 2 skipped as bad, ", 0), 0u)
      << error;
  EXPECT_EQ(error.find(" 0 MB in 0 s"), std::string::npos) << error;
  EXPECT_NE(error.find("\n  skipped empty/*: bag '" + empty + "': the bag is empty (no messages)"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("\n  skipped unindexed/*: bag '" + unindexed + "': cannot read the bag"),
            std::string::npos)
      << error;
}

// A cancel is seen between bags too: bags of one short episode (under the 256 messages between
// the in-bag checks, like the benchmark's) could not be cancelled at all.
TEST_F(BagIngestTest, ACancelStopsAnIngestOfSmallBagsAtTheNextBag) {
  for (int k = 0; k < 3; ++k) bag("small" + std::to_string(k), {SyntheticEpisode{}});
  CancelToken cancel;
  size_t bags_seen = 0;
  const auto progress = [&](const IngestProgress& p) {
    if (p.bags_done >= 1) cancel.cancel();
    bags_seen = p.bags_done;
  };
  EXPECT_THROW(ingestBags(params_, progress, &cancel), Cancelled);
  EXPECT_EQ(bags_seen, 1u) << "bags read after the cancel";
}

// Issue 15: a folder was "bag file does not exist"; the library says what it is (the command and
// the node expand a folder into its bags before they get here).
TEST_F(BagIngestTest, AFolderOrAFifoIsNamedForWhatItIs) {
  params_.bag_paths = {dir_.string()};
  EXPECT_EQ(ingestError(), "bag '" + dir_.string() +
                               "': is a folder, not a bag file (give its bags, or the folder to "
                               "ftncfm_ingest or ingest_node, which take every *.bag in it)");
  const std::string fifo = (dir_ / "pipe.bag").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  params_.bag_paths = {fifo};
  EXPECT_EQ(ingestError(), "bag '" + fifo + "': is not a regular file (a bag is read by seeking)");
}

// Issue 15: a corrupt connection header printed two bare console_bridge lines ("Error: Received
// an invalid TCPROS header ... at line 89 in header.cpp") before the error naming the bag. Now
// their text is in that error and nothing else is printed.
TEST_F(BagIngestTest, ACorruptConnectionHeaderIsOneErrorCarryingRosbagsReason) {
  const std::string path = bag("bad_header", {SyntheticEpisode{}});
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // The index's last connection record: its header field before "type=" gets an absurd length.
  const size_t field = bytes.rfind("type=");
  ASSERT_NE(field, std::string::npos);
  for (int i = 1; i <= 4; ++i) bytes[field - static_cast<size_t>(i)] = i == 1 ? 0x7f : '\xff';
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  testing::internal::CaptureStderr();
  const std::string error = ingestError();
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(error, "bag '" + path +
                       "': cannot read the bag (truncated, unindexed or not a bag; `rosbag "
                       "reindex` repairs an unindexed one): Error reading connection header "
                       "(rosbag: Received an invalid TCPROS header. Each element must be "
                       "prepended by a 4-byte length.)");
  EXPECT_EQ(printed, "");
  // The capture ends with the ingest: console_bridge prints again afterwards.
  testing::internal::CaptureStderr();
  CONSOLE_BRIDGE_logError("after the ingest");
  EXPECT_NE(testing::internal::GetCapturedStderr().find("after the ingest"), std::string::npos);
}

}  // namespace
}  // namespace ftncfm::ingest

namespace ftncfm::ingest {
namespace {

// Issue 15: real arm bags record the state as control_msgs/JointTrajectoryControllerState, a
// type not installed here: decoded from the definition in the bag, the state picked by path.
TEST_F(BagIngestTest, StateFromAControllerStateTypeNotInstalledHere) {
  SyntheticEpisode e;
  e.steps = 5;
  e.controller_state_topic = "/arm_controller/state";
  bag("controller", {e});
  params_.state_topic = "/arm_controller/state";
  params_.state_fields = {"actual.positions"};
  const Dataset d = ingestBags(params_).dataset;
  ASSERT_EQ(d.samples.size(), 5u);
  EXPECT_EQ(d.state_names,
            (std::vector<std::string>{"actual.positions[0]", "actual.positions[1]"}));
  for (const auto& s : d.samples) {
    ASSERT_EQ(s.obs.state.size(), 2u);
    EXPECT_FLOAT_EQ(s.obs.state[0], static_cast<float>(syntheticJoint(0, s.id.step)));
    EXPECT_FLOAT_EQ(s.obs.state[1], static_cast<float>(syntheticJoint(1, s.id.step)));
  }
  params_.joint_names = {"actual.positions[1]"};  // selected by name as with JointState
  EXPECT_EQ(ingestBags(params_).dataset.state_names, params_.joint_names);
  params_.joint_names = {};

  params_.state_fields = {"actual.position"};
  EXPECT_EQ(ingestError(),
            "bag '" + params_.bag_paths[0] +
                "', topic '/arm_controller/state': field path 'actual.position' in "
                "control_msgs/JointTrajectoryControllerState: trajectory_msgs/JointTrajectoryPoint "
                "has no field 'position' (it has: positions, velocities, accelerations, effort, "
                "time_from_start)");
  params_.state_fields = {"actual.positions"};

  // A damaged positions count in one message: located, and skipped like any bad episode.
  const std::string damaged = (dir_ / "damaged.bag").string();
  {
    SyntheticBagWriter writer(damaged);
    SyntheticEpisode rest = e;
    rest.controller_state_topic = "/arm_controller/state";
    writer.write(rest);
    ControllerState state;
    state.stamp_s = 1.25;
    state.joint_names = {"j0", "j1"};
    state.actual = state.desired = {0.0, 0.0};
    std::vector<uint8_t> bytes = serializeControllerState(state);
    // desired.positions' count: after the header (4 + 8 + 4 + "base_link") and joint_names.
    const size_t count_at = 4 + 8 + 4 + 9 + 4 + 2 * (4 + 2);
    const uint32_t huge = 0xFFFFFFFFu;
    std::memcpy(bytes.data() + count_at, &huge, 4);
    writer.writeRaw("/arm_controller/state", 1.25, kControllerStateType,
                    "10817c60c2486ef6b33e97dcd87f4474", controllerStateDefinition(), bytes);
  }
  params_.bag_paths.push_back(damaged);
  const std::string expected =
      "bag '" + damaged +
      "', topic '/arm_controller/state', t=1.250 s: episode 0: corrupt "
      "control_msgs/JointTrajectoryControllerState message (" +
      std::to_string(serializeControllerState({1.25, {"j0", "j1"}, {0, 0}, {0, 0}}).size()) +
      " bytes): desired.positions of 4294967295 entries needs at least 4294967295 x 8 bytes, "
      "only ";
  const std::string error = ingestError();
  EXPECT_EQ(error.substr(0, expected.size()), expected) << error;
  params_.on_bad_episode = OnBadEpisode::kSkip;
  const IngestResult r = ingestBags(params_);
  EXPECT_EQ(r.dataset.samples.size(), 5u);
  ASSERT_EQ(r.report.skipped.size(), 1u);
  EXPECT_EQ(r.report.skipped[0].bag, "damaged");
  EXPECT_EQ(r.report.skipped[0].reason.substr(0, expected.size()), expected);
}

TEST_F(BagIngestTest, ActionFromAnyTypeByPath) {
  SyntheticEpisode e;
  e.twist_action = true;
  const std::string path = bag("twist", {e});
  EXPECT_EQ(ingestError(),
            "bag '" + path +
                "', topic '/action': has type geometry_msgs/TwistStamped, expected "
                "sensor_msgs/Joy or std_msgs/Float32MultiArray or std_msgs/Float64MultiArray");
  params_.action_fields = {"twist.linear", "twist.angular.z"};
  const Dataset d = ingestBags(params_).dataset;
  ASSERT_EQ(d.samples.size(), 4u);
  EXPECT_EQ(d.action_names, params_.action_names);
  for (const auto& s : d.samples) EXPECT_EQ(s.action, syntheticAction(s.id.step));
}

TEST_F(BagIngestTest, InstructionFromAParameterOrAPerBagMappingFileWhenTheBagHasNone) {
  SyntheticEpisode e;
  e.instruction = "";
  const std::string a = bag("a", {e});
  const std::string b = bag("b", {e});
  EXPECT_EQ(ingestError(),
            "bag '" + a +
                "', topic '/instruction': missing topic: no instruction (std_msgs/String) "
                "recorded; give one with the instruction parameter or an "
                "instruction_mapping_file entry for 'a'");
  params_.instruction = "stack the cups";
  const std::string mapping = (dir_ / "instructions.json").string();
  std::ofstream(mapping) << R"({"a": "open the drawer"})";
  params_.instruction_mapping_file = mapping;
  const Dataset d = ingestBags(params_).dataset;
  ASSERT_EQ(d.samples.size(), 8u);
  for (const auto& s : d.samples) {
    EXPECT_EQ(s.obs.instruction, s.id.bag == "a" ? "open the drawer" : "stack the cups");
  }
  std::ofstream(mapping, std::ios::trunc) << R"({"a": 3})";
  try {
    ingestBags(params_);
    ADD_FAILURE() << "a bad mapping file was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()), "instruction mapping file '" + mapping +
                                             "': the value of 'a' is not a non-empty string");
  }
}

}  // namespace
}  // namespace ftncfm::ingest
