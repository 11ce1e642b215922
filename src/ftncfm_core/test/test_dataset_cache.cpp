#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"

namespace ftncfm {
namespace {

namespace fs = std::filesystem;

Dataset makeDataset() {
  Dataset d;
  d.state_names = {"joint_a", "joint_b"};
  d.action_names = {"vx", "vy", "vz", "gripper"};
  d.control_rate_hz = 10.0;
  for (uint32_t episode = 0; episode < 2; ++episode) {
    for (uint32_t step = 0; step < 3; ++step) {
      Sample s;
      s.id = SampleId{"bag_one", episode, step};
      s.task = episode == 0 ? "push" : "pick";
      s.obs.instruction = "do the thing " + std::to_string(episode);
      s.obs.image.width = 3;
      s.obs.image.height = 2;
      for (int i = 0; i < 18; ++i) s.obs.image.rgb.push_back(static_cast<uint8_t>(i * 7 + step));
      s.obs.state = {0.5f * step, -1.25f};
      s.action = {0.1f, -0.2f, std::numeric_limits<float>::denorm_min(), 1.0f};
      s.rebuildable = episode == 0;
      if (s.rebuildable) {  // episode 1 has no /tf: an empty scene state
        s.scene_state.objects = {{"blue_bowl", {{0.1, -0.2, 0.03}}, {{1, 0, 0, 0}}},
                                 {"red_cube", {{0.01 * step, 1e-17, 0.02}}, {{0.6, 0, 0, 0.8}}}};
        s.scene_state.joint_positions = {0.5 * step + 1e-12, -1.25};
      }
      d.samples.push_back(s);
    }
  }
  d.scene_specs["bag_one/0"] = R"({"objects": [], "seed": 3})";
  d.train_indices = {0, 1, 2};
  d.validation_indices = {3, 4, 5};
  return d;
}

class DatasetCacheTest : public ::testing::Test {
 protected:
  void SetUp() override { path_ = (dir_ / "sub" / "data.ftds").string(); }

  std::string bytesOf(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  }
  // The message of the runtime_error that loading `path` throws ("" if none).
  std::string loadError() {
    try {
      loadDatasetCache(path_);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }

  test::TempDir tmp_{"cache_test", test::TempDir::kPerTest};
  fs::path dir_ = tmp_.path();
  std::string path_;
};

TEST_F(DatasetCacheTest, RoundTripKeepsEverything) {
  const Dataset d = makeDataset();
  const std::string id = saveDatasetCache(d, path_);
  EXPECT_EQ(id.size(), 16u);
  EXPECT_EQ(id, datasetId(d));
  DatasetCacheInfo info;
  const Dataset back = loadDatasetCache(path_, &info);
  EXPECT_EQ(info.id, id);
  EXPECT_EQ(info.format_version, kDatasetCacheVersion);
  EXPECT_EQ(readDatasetCacheInfo(path_).id, id);
  EXPECT_EQ(back.state_names, d.state_names);
  EXPECT_EQ(back.action_names, d.action_names);
  EXPECT_EQ(back.control_rate_hz, d.control_rate_hz);
  EXPECT_EQ(back.scene_specs, d.scene_specs);
  EXPECT_EQ(back.train_indices, d.train_indices);
  EXPECT_EQ(back.validation_indices, d.validation_indices);
  ASSERT_EQ(back.samples.size(), d.samples.size());
  for (size_t i = 0; i < d.samples.size(); ++i) {
    const Sample& a = d.samples[i];
    const Sample& b = back.samples[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.task, b.task);
    EXPECT_EQ(a.obs.instruction, b.obs.instruction);
    EXPECT_EQ(a.obs.image.width, b.obs.image.width);
    EXPECT_EQ(a.obs.image.height, b.obs.image.height);
    EXPECT_EQ(a.obs.image.rgb, b.obs.image.rgb);
    EXPECT_EQ(a.obs.state, b.obs.state);
    EXPECT_EQ(a.action, b.action);
    EXPECT_EQ(a.rebuildable, b.rebuildable);
    ASSERT_EQ(a.scene_state.objects.size(), b.scene_state.objects.size());
    for (size_t k = 0; k < a.scene_state.objects.size(); ++k) {
      EXPECT_EQ(a.scene_state.objects[k].name, b.scene_state.objects[k].name);
      EXPECT_EQ(a.scene_state.objects[k].pos, b.scene_state.objects[k].pos);
      EXPECT_EQ(a.scene_state.objects[k].quat, b.scene_state.objects[k].quat);
    }
    EXPECT_EQ(a.scene_state.joint_positions, b.scene_state.joint_positions);  // bit for bit
  }
  EXPECT_FALSE(back.samples[0].scene_state.empty());
  EXPECT_TRUE(back.samples[3].scene_state.empty());
  EXPECT_EQ(datasetId(back), id);
  // Nothing but the cache itself is left in the directory.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "sub"), fs::directory_iterator()), 1);
}

TEST_F(DatasetCacheTest, IdChangesWithContent) {
  Dataset d = makeDataset();
  const std::string id = datasetId(d);
  d.samples[4].obs.image.rgb[5] ^= 1;
  EXPECT_NE(datasetId(d), id);
  d = makeDataset();
  d.validation_indices = {5, 4, 3};
  EXPECT_NE(datasetId(d), id);
  d = makeDataset();
  d.samples[1].scene_state.objects[1].pos[1] = 0.0;  // was 1e-17
  EXPECT_NE(datasetId(d), id);
}

TEST_F(DatasetCacheTest, EmptyDatasetRoundTrips) {
  saveDatasetCache(Dataset{}, path_);
  EXPECT_TRUE(loadDatasetCache(path_).samples.empty());
}

TEST_F(DatasetCacheTest, FlippedByteIsDetected) {
  saveDatasetCache(makeDataset(), path_);
  std::string bytes = bytesOf(path_);
  bytes[bytes.size() / 2] ^= 0x40;
  writeBytes(path_, bytes);
  const std::string error = loadError();
  EXPECT_NE(error.find("checksum mismatch"), std::string::npos) << error;
  EXPECT_NE(error.find(path_), std::string::npos) << error;
}

TEST_F(DatasetCacheTest, TruncatedFileIsDetected) {
  saveDatasetCache(makeDataset(), path_);
  const std::string bytes = bytesOf(path_);
  for (size_t keep : {bytes.size() - 1, bytes.size() / 2, size_t{20}, size_t{0}}) {
    writeBytes(path_, bytes.substr(0, keep));
    const std::string error = loadError();
    EXPECT_NE(error.find("truncated"), std::string::npos) << keep << ": " << error;
  }
  writeBytes(path_, bytes + "x");
  EXPECT_NE(loadError().find("unexpected bytes"), std::string::npos);
}

TEST_F(DatasetCacheTest, WrongMagicAndVersionAreDetected) {
  saveDatasetCache(makeDataset(), path_);
  std::string bytes = bytesOf(path_);
  std::string wrong_magic = bytes;
  wrong_magic[0] = 'X';
  writeBytes(path_, wrong_magic);
  EXPECT_NE(loadError().find("wrong magic"), std::string::npos);
  writeBytes(path_, "hello");
  EXPECT_NE(loadError().find("wrong magic"), std::string::npos);
  std::string wrong_version = bytes;
  wrong_version[8] = 7;
  writeBytes(path_, wrong_version);
  const std::string error = loadError();
  EXPECT_NE(error.find("unsupported format version 7"), std::string::npos) << error;
}

TEST_F(DatasetCacheTest, MissingFileNamesThePath) {
  const std::string error = loadError();
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  EXPECT_NE(error.find(path_), std::string::npos) << error;
}

TEST_F(DatasetCacheTest, FailedWriteLeavesNothingBehind) {
  // A sample whose image does not match its size makes the writer throw half-way.
  Dataset bad = makeDataset();
  bad.samples[3].obs.image.rgb.pop_back();
  EXPECT_THROW(saveDatasetCache(bad, path_), std::runtime_error);
  EXPECT_FALSE(fs::exists(path_));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "sub"), fs::directory_iterator()), 0);
  // A failed overwrite keeps the old cache intact.
  const std::string id = saveDatasetCache(makeDataset(), path_);
  EXPECT_THROW(saveDatasetCache(bad, path_), std::runtime_error);
  EXPECT_EQ(loadDatasetCache(path_).samples.size(), 6u);
  EXPECT_EQ(readDatasetCacheInfo(path_).id, id);
  Dataset bad_index = makeDataset();
  bad_index.train_indices.push_back(99);
  EXPECT_THROW(saveDatasetCache(bad_index, path_), std::runtime_error);
}

// Issue 15: a save killed before its rename (SIGKILL during the write) leaves <path>.tmp.<pid>;
// the next save removes it once that process is gone, and keeps a live writer's and other files.
TEST_F(DatasetCacheTest, ASaveRemovesThePartialFileOfAKilledOne) {
  fs::create_directories(dir_ / "sub");
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ASSERT_GT(gone, 0);
  ::waitpid(gone, nullptr, 0);  // reaped: no process has this pid now
  const std::string stale = path_ + ".tmp." + std::to_string(gone);
  const std::string live = path_ + ".tmp." + std::to_string(::getppid());
  const std::string other = path_ + ".tmp.notapid";
  for (const auto& file : {stale, live, other}) std::ofstream(file) << "partial";
  saveDatasetCache(makeDataset(), path_);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_EQ(loadDatasetCache(path_).samples.size(), 6u);
}

}  // namespace
}  // namespace ftncfm
