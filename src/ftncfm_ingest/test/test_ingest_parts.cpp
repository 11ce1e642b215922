// The ROS-free parts of ingest: image decoding, stream sampling, object poses, tasks, the split,
// parameters.
#include <gtest/gtest.h>

#include <cstring>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/episode_assembly.h"
#include "ftncfm_ingest/image_decode.h"
#include "ftncfm_ingest/ingest_params.h"
#include "ftncfm_ingest/object_pose_buffer.h"
#include "ftncfm_ingest/stream_sync.h"
#include "ftncfm_ingest/task_resolver.h"
#include "ftncfm_ingest/validation_split.h"

namespace ftncfm::ingest {
namespace {

// 2x1 image: a red and a blue pixel, in RGB.
const std::vector<uint8_t> kRedBlue = {200, 10, 20, 30, 40, 250};

TEST(ImageDecode, RawEncodingsBecomeRgb) {
  Image rgb = decodeRawImage("rgb8", 2, 1, 6, kRedBlue.data(), kRedBlue.size());
  EXPECT_EQ(rgb.rgb, kRedBlue);
  const std::vector<uint8_t> bgr = {20, 10, 200, 250, 40, 30};
  EXPECT_EQ(decodeRawImage("bgr8", 2, 1, 6, bgr.data(), bgr.size()).rgb, kRedBlue);
  const std::vector<uint8_t> mono = {7, 99};
  EXPECT_EQ(decodeRawImage("mono8", 2, 1, 2, mono.data(), mono.size()).rgb,
            (std::vector<uint8_t>{7, 7, 7, 99, 99, 99}));
  // A padded row (step 8 > 6) is read without the padding.
  const std::vector<uint8_t> padded = {200, 10, 20, 30, 40, 250, 0, 0};
  const Image p = decodeRawImage("rgb8", 2, 1, 8, padded.data(), padded.size());
  EXPECT_EQ(p.rgb, kRedBlue);
  EXPECT_EQ(p.width, 2);
  EXPECT_EQ(p.height, 1);
}

TEST(ImageDecode, RejectsWrongSizesAndEncodings) {
  const auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string short_data =
      message([] { decodeRawImage("rgb8", 2, 1, 6, kRedBlue.data(), kRedBlue.size() - 1); });
  EXPECT_NE(short_data.find("5 bytes"), std::string::npos) << short_data;
  EXPECT_FALSE(message([] { decodeRawImage("rgb8", 3, 1, 6, kRedBlue.data(), 6); }).empty());
  const std::string unknown =
      message([] { decodeRawImage("yuv422", 2, 1, 6, kRedBlue.data(), 6); });
  EXPECT_NE(unknown.find("unsupported image encoding 'yuv422'"), std::string::npos) << unknown;
  const std::vector<uint8_t> garbage = {1, 2, 3, 4, 5};
  EXPECT_NE(message([&] {
              decodeCompressedImage("jpeg", garbage.data(), garbage.size());
            }).find("neither JPEG"),
            std::string::npos);
  std::vector<uint8_t> broken_png = {0x89, 'P', 'N', 'G', 0, 0, 0};
  EXPECT_NE(message([&] {
              decodeCompressedImage("png", broken_png.data(), broken_png.size());
            }).find("cannot decode the PNG"),
            std::string::npos);
}

// A file holding `bgr` as OpenCV writes it.
std::vector<uint8_t> encode(const std::string& ext, const cv::Mat& bgr) {
  std::vector<uint8_t> out;
  EXPECT_TRUE(cv::imencode(ext, bgr, out));
  return out;
}

TEST(ImageDecode, CompressedChannelOrderFollowsTheFormat) {
  const cv::Mat bgr(4, 4, CV_8UC3, cv::Scalar(250, 40, 30));  // RGB (30, 40, 250)
  for (const std::string ext : {".png", ".jpg"}) {
    const int tol = ext == ".png" ? 0 : 3;
    const auto normal = encode(ext, bgr);
    for (const std::string format :
         {"rgb8; jpeg compressed bgr8", "bgr8; png compressed bgr8", ""}) {
      const Image im = decodeCompressedImage(format, normal.data(), normal.size());
      ASSERT_EQ(im.width, 4);
      EXPECT_NEAR(im.pixel(1, 1)[0], 30, tol) << ext << " " << format;
      EXPECT_NEAR(im.pixel(1, 1)[2], 250, tol) << ext << " " << format;
    }
    // "compressed rgb8": the writer put RGB bytes where the file expects BGR.
    cv::Mat swapped;
    cv::cvtColor(bgr, swapped, cv::COLOR_BGR2RGB);
    const auto rgb_file = encode(ext, swapped);
    const Image im =
        decodeCompressedImage("rgb8; png compressed rgb8", rgb_file.data(), rgb_file.size());
    EXPECT_NEAR(im.pixel(2, 3)[0], 30, tol);
    EXPECT_NEAR(im.pixel(2, 3)[2], 250, tol);
    const Image mono =
        decodeCompressedImage("mono8; png compressed mono8", normal.data(), normal.size());
    EXPECT_EQ(mono.pixel(0, 0)[0], mono.pixel(0, 0)[2]);
  }
}

// The formats real robots record besides 8-bit colour: 16-bit intensities are decoded (scaled to
// 8 bits), depth and other measurement images, raw Bayer mosaics and codecs other than JPEG and
// PNG are refused with what they are (a depth PNG was once ingested as a near-black image).
TEST(ImageDecode, SixteenBitIntensitiesScaleToEightBits) {
  const std::vector<uint16_t> mono16 = {0, 65535};
  const Image mono =
      decodeRawImage("mono16", 2, 1, 4, reinterpret_cast<const uint8_t*>(mono16.data()), 4);
  EXPECT_EQ(mono.rgb, (std::vector<uint8_t>{0, 0, 0, 255, 255, 255}));
  const std::vector<uint16_t> bgr16 = {257 * 20, 257 * 10, 257 * 200, 0, 0, 65535};
  const Image color =
      decodeRawImage("bgr16", 2, 1, 12, reinterpret_cast<const uint8_t*>(bgr16.data()), 12);
  EXPECT_EQ(color.rgb, (std::vector<uint8_t>{200, 10, 20, 255, 0, 0}));
  // 16-bit colour needs twice the bytes per row of 8-bit.
  EXPECT_THROW(decodeRawImage("rgb16", 2, 1, 6, reinterpret_cast<const uint8_t*>(bgr16.data()), 6),
               std::invalid_argument);
}

TEST(ImageDecode, DepthBayerAndUnknownCodecsAreRefusedWithTheReason) {
  const auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::vector<uint8_t> raw(8, 0);
  for (const std::string encoding : {"16UC1", "32FC1"}) {
    const std::string why =
        message([&] { decodeRawImage(encoding, 2, 1, 4, raw.data(), raw.size()); });
    EXPECT_NE(why.find("'" + encoding + "' is a depth or measurement image"), std::string::npos)
        << why;
  }
  const std::string bayer = message([&] { decodeRawImage("bayer_rggb8", 2, 1, 2, raw.data(), 2); });
  EXPECT_NE(bayer.find("raw Bayer mosaic: debayer it first"), std::string::npos) << bayer;

  // A depth camera's PNG as image_transport writes it: 16-bit millimetres.
  const cv::Mat depth(4, 4, CV_16UC1, cv::Scalar(1234));
  const auto depth_png = encode(".png", depth);
  const std::string png16 = message(
      [&] { decodeCompressedImage("16UC1; png compressed", depth_png.data(), depth_png.size()); });
  EXPECT_NE(png16.find("holds a depth or measurement image (16UC1)"), std::string::npos) << png16;
  // compressed_depth_image_transport: a 12-byte config header, then the PNG.
  std::vector<uint8_t> compressed_depth(12, 0);
  compressed_depth.insert(compressed_depth.end(), depth_png.begin(), depth_png.end());
  const std::string cdepth = message([&] {
    decodeCompressedImage("16UC1; compressedDepth png", compressed_depth.data(),
                          compressed_depth.size());
  });
  EXPECT_NE(cdepth.find("is a depth map (compressedDepth)"), std::string::npos) << cdepth;
  // QOI (magic "qoif") from a codec plugin: named, not mistaken for corrupt JPEG.
  const std::vector<uint8_t> qoi = {'q', 'o', 'i', 'f', 0, 0, 0, 4, 0, 0, 0, 4, 3, 0};
  const std::string q =
      message([&] { decodeCompressedImage("rgb8; qoi compressed rgb8", qoi.data(), qoi.size()); });
  EXPECT_NE(q.find("codec 'qoi' is not supported (JPEG and PNG are)"), std::string::npos) << q;
  // A 16-bit colour PNG is colour: decoded.
  const cv::Mat bgr16(2, 2, CV_16UC3, cv::Scalar(0, 0, 65535));
  const auto png_rgb16 = encode(".png", bgr16);
  const Image im =
      decodeCompressedImage("bgr16; png compressed bgr16", png_rgb16.data(), png_rgb16.size());
  EXPECT_EQ(im.pixel(1, 1)[0], 255);
  EXPECT_EQ(im.pixel(1, 1)[2], 0);
}

TEST(ImageDecode, ResizeAveragesWhenShrinking) {
  Image im;
  im.width = 4;
  im.height = 2;
  for (int i = 0; i < 8; ++i) {
    const uint8_t v = i % 2 ? 200 : 100;
    im.rgb.insert(im.rgb.end(), {v, v, v});
  }
  const Image small = resizeImage(im, 2, 1);
  ASSERT_EQ(small.rgb.size(), 6u);
  EXPECT_NEAR(small.rgb[0], 150, 1);
  EXPECT_EQ(resizeImage(im, 4, 2).rgb, im.rgb);
  EXPECT_EQ(resizeImage(im, 8, 4).rgb.size(), 8u * 4 * 3);
}

TEST(StreamSync, NearestWithinTolerance) {
  const std::vector<int64_t> t = {100, 200, 300};
  EXPECT_EQ(nearestIndex(t, 140, 50), size_t{0});
  EXPECT_EQ(nearestIndex(t, 160, 50), size_t{1});
  EXPECT_EQ(nearestIndex(t, 150, 50), size_t{0});  // ties go to the earlier one
  EXPECT_FALSE(nearestIndex(t, 360, 50));
  EXPECT_FALSE(nearestIndex(t, 20, 50));
  EXPECT_FALSE(nearestIndex({}, 20, 50));
}

TEST(StreamSync, LinearInterpolatesBetweenNeighbours) {
  ScalarSeries s;
  s.push(200, 2.0);
  s.push(100, 1.0);  // out of order: finalize sorts
  s.finalize();
  EXPECT_DOUBLE_EQ(*s.at(125, StateSync::kLinear, 30), 1.25);
  EXPECT_DOUBLE_EQ(*s.at(125, StateSync::kNearest, 30), 1.0);
  EXPECT_FALSE(s.at(150, StateSync::kLinear, 30));  // 50 from both neighbours
  EXPECT_FALSE(s.at(150, StateSync::kNearest, 30));
  EXPECT_DOUBLE_EQ(*s.at(150, StateSync::kLinear, 50), 1.5);
  EXPECT_DOUBLE_EQ(*s.at(220, StateSync::kLinear, 30), 2.0);  // past the end: nearest
  EXPECT_DOUBLE_EQ(*s.at(200, StateSync::kLinear, 0), 2.0);
}

TEST(EpisodeAssembly, DerivesActionsFromTheNextState) {
  EpisodeStreams streams;
  for (int k = 0; k < 5; ++k) {
    const int64_t t = 1'000'000'000 + k * 100'000'000;
    streams.image_times.push_back(t);
    Image im;
    im.width = im.height = 1;
    im.rgb = {static_cast<uint8_t>(k), 0, 0};
    streams.images.push_back(im);
    streams.joints["a"].push(t, 0.5 * k * k);
    streams.joints["b"].push(t, 1.0);
  }
  StepGrid grid;
  grid.state_joints = {"a", "b"};
  grid.derive_actions = true;
  grid.action_joints = {"a"};
  const AssembledEpisode out = assembleEpisode(streams, grid);
  ASSERT_EQ(out.samples.size(), 4u);  // the last state has no successor
  for (uint32_t k = 0; k < 4; ++k) {
    EXPECT_EQ(out.samples[k].id.step, k);
    EXPECT_EQ(out.samples[k].obs.image.rgb[0], k);
    ASSERT_EQ(out.samples[k].action.size(), 1u);
    EXPECT_NEAR(out.samples[k].action[0], (0.5 * (k + 1) * (k + 1) - 0.5 * k * k) * 10, 1e-4);
  }
  grid.action_joints = {"missing"};
  EXPECT_THROW(assembleEpisode(streams, grid), std::invalid_argument);
}

TEST(EpisodeAssembly, DropsStepsWithoutDataInTolerance) {
  EpisodeStreams streams;
  for (int k = 0; k < 4; ++k) {
    const int64_t t = k * 100'000'000;
    if (k != 2) {  // no image at step 2
      streams.image_times.push_back(t);
      streams.images.emplace_back();
    }
    streams.joints["a"].push(t, k);
    streams.action_times.push_back(t);
    streams.actions.push_back({static_cast<float>(k)});
  }
  StepGrid grid;
  grid.state_joints = {"a"};
  const AssembledEpisode out = assembleEpisode(streams, grid);
  ASSERT_EQ(out.samples.size(), 3u);
  EXPECT_EQ(out.steps_unsynced, 1u);
  EXPECT_EQ(out.samples[2].id.step, 3u);
  EXPECT_EQ(out.samples[2].action[0], 3.0f);
}

TEST(ObjectPoseBuffer, LooksUpTheWorldsChildrenInAnyInsertionOrder) {
  ObjectPoseBuffer poses("/world");
  const double s = std::sqrt(0.5);
  // Out of time order, tf1-style leading slashes, a frame below an object.
  poses.add("world", "/cube", 300, {3, 0, 0}, {s, 0, 0, s});  // 90 degrees about z
  poses.add("/world", "cube", 100, {1, 0, 0}, {1, 0, 0, 0});
  poses.add("world", "ball", 100, {0, 1, 0}, {1, 0, 0, 0});
  poses.add("world", "ball", 300, {0, 1, 0}, {1, 0, 0, 0});
  poses.add("cube", "cube_marker", 100, {0, 0, 1}, {1, 0, 0, 0});
  poses.add("cube", "cube_marker", 300, {0, 0, 1}, {1, 0, 0, 0});
  EXPECT_EQ(poses.objects(), (std::vector<std::string>{"ball", "cube"}));

  const std::vector<ObjectPose> mid = poses.posesAt(200, 0);
  ASSERT_EQ(mid.size(), 2u);
  EXPECT_EQ(mid[0].name, "ball");
  EXPECT_EQ(mid[1].name, "cube");
  EXPECT_NEAR(mid[1].pos[0], 2.0, 1e-12);  // halfway
  const double c = std::cos(M_PI / 8);     // slerp: 45 degrees about z
  EXPECT_NEAR(mid[1].quat[0], c, 1e-9);
  EXPECT_NEAR(mid[1].quat[3], std::sqrt(1 - c * c), 1e-9);

  EXPECT_NEAR(poses.posesAt(330, 50)[1].pos[0], 3.0, 1e-12);  // past the end within tolerance
  try {
    poses.posesAt(400, 50);
    ADD_FAILURE() << "no error past the end";
  } catch (const PoseLookupError& e) {
    EXPECT_EQ(e.timeNs(), 400);
    EXPECT_NE(std::string(e.what()).find("no pose of 'ball' in frame 'world'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(poses.posesAt(10, 50), PoseLookupError);  // before the start

  const double nan = std::nan("");
  EXPECT_THROW(poses.add("world", "cube", 400, {nan, 0, 0}, {1, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(poses.add("world", "cube", 400, {0, 0, 0}, {2, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(poses.add("world", "", 400, {0, 0, 0}, {1, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(poses.add("cube", "cube", 400, {0, 0, 0}, {1, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(ObjectPoseBuffer(""), std::invalid_argument);
}

TEST(EpisodeAssembly, SceneStatesOnlyWithObjectPoses) {
  EpisodeStreams streams;
  for (int k = 0; k < 3; ++k) {
    const int64_t t = 1'000'000'000 + k * 100'000'000;
    streams.image_times.push_back(t);
    streams.images.emplace_back();
    streams.joints["a"].push(t, 0.1 + 1e-9 * k);  // below float precision: kept in double
    streams.action_times.push_back(t);
    streams.actions.push_back({0.f});
  }
  StepGrid grid;
  grid.state_joints = {"a"};
  for (const Sample& s : assembleEpisode(streams, grid).samples) EXPECT_TRUE(s.scene_state.empty());
  streams.object_poses.emplace("world");
  streams.object_poses->add("world", "cube", 1'000'000'000, {1, 2, 3}, {1, 0, 0, 0});
  streams.object_poses->add("world", "cube", 1'200'000'000, {1, 2, 3}, {1, 0, 0, 0});
  const AssembledEpisode out = assembleEpisode(streams, grid);
  ASSERT_EQ(out.samples.size(), 3u);
  for (uint32_t k = 0; k < 3; ++k) {
    const SceneState& state = out.samples[k].scene_state;
    ASSERT_EQ(state.objects.size(), 1u);
    EXPECT_EQ(state.objects[0].pos, (std::array<double, 3>{{1, 2, 3}}));
    ASSERT_EQ(state.joint_positions.size(), 1u);
    EXPECT_DOUBLE_EQ(state.joint_positions[0], 0.1 + 1e-9 * k);
  }
}

TEST(TaskResolver, NormalizesInstructions) {
  EXPECT_EQ(normalizeInstruction("  Push the  RED cube\tleft of the bowl. "),
            "push the red cube left of the bowl");
  EXPECT_EQ(normalizeInstruction("pick it up!?"), "pick it up");
}

TEST(TaskResolver, FollowsTheSourceOrder) {
  const test::TempDir dir("task_resolver");
  const std::string file = dir.file("tasks.json");
  std::ofstream(file) << R"({"Push the red cube.": "push", "pick the ball": "pick"})";
  IngestParams p;
  EXPECT_EQ(TaskResolver(p).resolve("", "Push  the red cube"), "push the red cube");
  EXPECT_EQ(TaskResolver(p).resolve("explicit", "Push the red cube"), "explicit");
  p.task_mapping_file = file;
  EXPECT_EQ(TaskResolver(p).resolve("", "push the RED cube"), "push");
  EXPECT_EQ(TaskResolver(p).resolve("explicit", "push the red cube"), "explicit");
  EXPECT_THROW(TaskResolver(p).resolve("", "open the door"), std::invalid_argument);
  p.task_source = TaskSource::kInstruction;
  EXPECT_EQ(TaskResolver(p).resolve("explicit", "Pick the ball"), "pick the ball");
  p.task_source = TaskSource::kTopic;
  EXPECT_THROW(TaskResolver(p).resolve("", "pick the ball"), std::invalid_argument);
  p.task_source = TaskSource::kFixed;
  p.fixed_task = "all";
  EXPECT_EQ(TaskResolver(p).resolve("x", "y"), "all");
  std::ofstream(file) << "[1, 2]";
  EXPECT_THROW(TaskResolver{p}, std::runtime_error);
  std::filesystem::remove(file);
  EXPECT_THROW(TaskResolver{p}, std::runtime_error);
}

Dataset episodesOf(const std::map<std::string, int>& episodes_per_task, int steps = 3) {
  Dataset d;
  uint32_t bag = 0;
  for (const auto& [task, n] : episodes_per_task) {
    for (int e = 0; e < n; ++e, ++bag) {
      for (int k = 0; k < steps; ++k) {
        Sample s;
        s.id = SampleId{"bag" + std::to_string(bag), 0, static_cast<uint32_t>(k)};
        s.task = task;
        d.samples.push_back(s);
      }
    }
  }
  return d;
}

std::set<std::string> validationEpisodes(const Dataset& d) {
  std::set<std::string> out;
  for (size_t i : d.validation_indices) out.insert(d.samples[i].id.bag);
  return out;
}

TEST(ValidationSplit, WholeEpisodesPerTaskBySeed) {
  Dataset d = episodesOf({{"push", 20}, {"pick", 10}, {"solo", 1}});
  splitValidationEpisodes(d, 0.1, 7);
  EXPECT_EQ(d.train_indices.size() + d.validation_indices.size(), d.samples.size());
  std::map<std::string, std::set<std::string>> val_by_task;
  for (size_t i : d.validation_indices) val_by_task[d.samples[i].task].insert(d.samples[i].id.bag);
  EXPECT_EQ(val_by_task["push"].size(), 2u);
  EXPECT_EQ(val_by_task["pick"].size(), 1u);
  EXPECT_EQ(val_by_task.count("solo"), 0u);        // a task's only episode stays in training
  EXPECT_EQ(d.validation_indices.size(), 3u * 3);  // whole episodes: every step
  for (size_t i : d.train_indices) {
    EXPECT_EQ(val_by_task[d.samples[i].task].count(d.samples[i].id.bag), 0u);
  }
  // Deterministic by seed; another seed picks other episodes.
  Dataset again = episodesOf({{"push", 20}, {"pick", 10}, {"solo", 1}});
  splitValidationEpisodes(again, 0.1, 7);
  EXPECT_EQ(again.validation_indices, d.validation_indices);
  bool differs = false;
  for (uint64_t seed = 8; seed < 12 && !differs; ++seed) {
    splitValidationEpisodes(again, 0.1, seed);
    differs = validationEpisodes(again) != validationEpisodes(d);
  }
  EXPECT_TRUE(differs);
  splitValidationEpisodes(again, 0.0, 7);
  EXPECT_TRUE(again.validation_indices.empty());
  Dataset two = episodesOf({{"t", 2}});
  splitValidationEpisodes(two, 0.9, 1);
  EXPECT_EQ(validationEpisodes(two).size(), 1u);  // never all of a task
}

// Recorded data sets and committed results depend on which episodes are held out: the ranking keeps
// FNV-1a's legacy basis (ftncfm_core/checksum.h), and this pins its choice (the standard basis
// would hold out bag3, bag5 and bag6).
TEST(ValidationSplit, HeldOutEpisodesArePinned) {
  Dataset d = episodesOf({{"t", 10}});
  splitValidationEpisodes(d, 0.3, 7);
  EXPECT_EQ(validationEpisodes(d), (std::set<std::string>{"bag0", "bag8", "bag9"}));
}

TEST(IngestParams, SetParsesAndRejects) {
  IngestParams p;
  p.set("joint_names", {"a,b", "c"});
  EXPECT_EQ(p.joint_names, (std::vector<std::string>{"a", "b", "c"}));
  p.set("state_sync", {"nearest"});
  EXPECT_EQ(p.state_sync, StateSync::kNearest);
  p.set("action_rate_hz", {"20"});
  EXPECT_EQ(p.action_rate_hz, 20.0);
  p.set("drop_failed_episodes", {"false"});
  EXPECT_FALSE(p.drop_failed_episodes);
  const auto error = [&](const std::string& name, const std::string& value) {
    try {
      p.set(name, {value});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("segmentation", "chunks").find("'segmentation'"), std::string::npos);
  EXPECT_NE(error("action_rate_hz", "fast").find("not a finite number"), std::string::npos);
  EXPECT_NE(error("no_such", "1").find("unknown parameter"), std::string::npos);
  EXPECT_THROW(p.validate(), std::invalid_argument);  // no bags
  p.bag_paths = {"x.bag"};
  EXPECT_NO_THROW(p.validate());
  p.validation_fraction = 1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.validation_fraction = 0.1;
  p.set("world_frame", {""});
  try {
    p.validate();
    ADD_FAILURE() << "an empty world frame with a tf topic passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'world_frame'"), std::string::npos) << e.what();
  }
  p.set("tf_topic", {""});  // no object poses: no world frame needed
  EXPECT_NO_THROW(p.validate());
  EXPECT_GE(IngestParams::names().size(), 27u);
}

}  // namespace
}  // namespace ftncfm::ingest

namespace ftncfm::ingest {
namespace {

// A few hundred bytes of PNG whose header claims 100000 x 100000 pixels: refused from the header
// before the decoder allocates 30 GB.
TEST(ImageDecode, ACompressedImageClaimingAHugeSizeIsRefusedBeforeDecoding) {
  std::vector<uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)), png));
  const uint8_t huge[4] = {0x00, 0x01, 0x86, 0xA0};  // 100000, big-endian
  std::memcpy(png.data() + 16, huge, 4);
  std::memcpy(png.data() + 20, huge, 4);
  try {
    decodeCompressedImage("rgb8; png compressed bgr8", png.data(), png.size());
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "PNG header (format 'rgb8; png compressed bgr8') claims 10000000000 pixels, more "
              "than 33554432: corrupt");
  }
}

}  // namespace
}  // namespace ftncfm::ingest
