// Stage 2's scene rebuild (issue 11 item 3): episodes recorded with the project's recorder and
// ingested into a cache; from the reloaded cache alone, the unmodified scene of mid-episode steps
// re-renders the ingested image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "ftncfm_contrast/scene_rebuild.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_sim/demo_recorder.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm::contrast {
namespace {

double meanAbsDiff(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 255.0;
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

// Recording at a small non-square resolution, ingest shrinking it by 2: the rebuild must use
// the recorder's resolution and ingest's resize both.
sim::RenderOptions recorderRender() {
  sim::RenderOptions render;
  render.width = 64;
  render.height = 48;
  return render;
}

// Three recorded episodes (three tasks), ingested, cached and reloaded once for all tests.
class SceneRebuildTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir("scene_rebuild");
    sim::DemoRecorderParams recorder;
    recorder.render = recorderRender();
    const std::vector<std::string> tasks = sim::taskNames();
    sim::RecordRequest request;
    request.tasks = {tasks.front(), tasks[tasks.size() / 2], tasks.back()};
    request.seed = 21;
    request.output_dir = tmp_->file("bags");
    CancelToken never;
    const sim::RecordOutcome recorded = sim::DemoRecorder(recorder).record(request, {}, never);

    ingest::IngestParams params;
    params.bag_paths = recorded.bags;
    params.image_width = 32;
    params.image_height = 24;
    const std::string cache = tmp_->file("data.ftds");
    saveDatasetCache(ingest::ingestBags(params).dataset, cache);
    data_ = new Dataset(loadDatasetCache(cache));  // only the cache from here on
  }
  static void TearDownTestSuite() {
    delete data_;
    delete tmp_;
  }

  // Sample indices of each episode ("bag/episode"), in step order.
  static std::map<std::string, std::vector<size_t>> episodes() {
    std::map<std::string, std::vector<size_t>> out;
    for (size_t i = 0; i < data_->samples.size(); ++i) {
      const SampleId& id = data_->samples[i].id;
      out[id.bag + "/" + std::to_string(id.episode)].push_back(i);
    }
    return out;
  }

  static test::TempDir* tmp_;
  static Dataset* data_;
};

test::TempDir* SceneRebuildTest::tmp_ = nullptr;
Dataset* SceneRebuildTest::data_ = nullptr;

TEST_F(SceneRebuildTest, IngestRecordsEachStepsSceneState) {
  ASSERT_EQ(episodes().size(), 3u);
  for (const Sample& s : data_->samples) {
    SCOPED_TRACE(s.id.str());
    EXPECT_TRUE(s.rebuildable);
    const sim::SceneSpec spec = sim::SceneSpec::fromJson(
        data_->scene_specs.at(s.id.bag + "/" + std::to_string(s.id.episode)));
    ASSERT_EQ(s.scene_state.objects.size(), spec.objects.size());
    for (size_t k = 1; k < s.scene_state.objects.size(); ++k) {
      EXPECT_LT(s.scene_state.objects[k - 1].name, s.scene_state.objects[k].name);
    }
    // The float state S was made from these doubles.
    ASSERT_EQ(s.scene_state.joint_positions.size(), s.obs.state.size());
    for (size_t j = 0; j < s.obs.state.size(); ++j) {
      EXPECT_EQ(static_cast<float>(s.scene_state.joint_positions[j]), s.obs.state[j]);
    }
  }
}

TEST_F(SceneRebuildTest, UnmodifiedSceneReRendersTheIngestedImageAtMidEpisodeSteps) {
  SceneRenderer renderer(recorderRender());
  for (const auto& [episode, indices] : episodes()) {
    const size_t n = indices.size();
    ASSERT_GE(n, 8u) << episode;
    const sim::SceneSpec initial = sim::SceneSpec::fromJson(data_->scene_specs.at(episode));
    const std::vector<double> start = {initial.gripper_start[0], initial.gripper_start[1],
                                       initial.gripper_start[2], 0.0, 0.0};
    for (size_t at : {n / 4, n / 2, 3 * n / 4}) {
      const Sample& s = data_->samples[indices[at]];
      SCOPED_TRACE(s.id.str());
      const RebuiltScene rebuilt = rebuildScene(*data_, indices[at]);
      const Image image = renderer.render(rebuilt.spec, rebuilt.joint_positions, s.obs.image.width,
                                          s.obs.image.height);
      const double diff = meanAbsDiff(image, s.obs.image);
      EXPECT_LT(diff, 1.0);
      // It is this step's image, not a neighbour's: V was taken before the step's action, with
      // the poses and joints recorded with it.
      for (size_t neighbour : {indices[at - 1], indices[at + 1]}) {
        EXPECT_LT(diff, meanAbsDiff(image, data_->samples[neighbour].obs.image))
            << "neighbour " << data_->samples[neighbour].id.str();
      }
      // The test can tell: the episode's initial scene does not pass as this step.
      const Image initial_image =
          renderer.render(initial, start, s.obs.image.width, s.obs.image.height);
      EXPECT_GT(meanAbsDiff(initial_image, s.obs.image), 1.0);
    }
  }
}

TEST_F(SceneRebuildTest, RendererLeavesItsEnvironmentInTheRebuiltState) {
  SceneRenderer renderer(recorderRender());
  EXPECT_THROW(renderer.env(), std::logic_error);
  const size_t index = episodes().begin()->second[5];
  const RebuiltScene rebuilt = rebuildScene(*data_, index);
  const Sample& s = data_->samples[index];
  renderer.render(rebuilt.spec, rebuilt.joint_positions, s.obs.image.width, s.obs.image.height);
  const std::vector<double> joints = renderer.env().jointPositions();
  ASSERT_EQ(joints.size(), rebuilt.joint_positions.size());
  for (size_t j = 0; j < joints.size(); ++j)
    EXPECT_DOUBLE_EQ(joints[j], rebuilt.joint_positions[j]);
  for (const ObjectPose& o : s.scene_state.objects) {
    const sim::Pose pose = renderer.env().objectPose(o.name);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pose.pos[k], o.pos[k], 1e-9) << o.name;
  }
}

std::string errorOf(const Dataset& data, size_t index) {
  try {
    rebuildScene(data, index);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "rebuildScene did not throw std::invalid_argument";
  return "";
}

TEST_F(SceneRebuildTest, RefusesSamplesItCannotRebuildNamingThem) {
  const size_t index = episodes().begin()->second[3];
  const Sample& s = data_->samples[index];
  const std::string key = s.id.bag + "/" + std::to_string(s.id.episode);
  EXPECT_NO_THROW(rebuildScene(*data_, index));

  Dataset no_spec = *data_;
  no_spec.scene_specs.erase(key);
  std::string error = errorOf(no_spec, index);
  EXPECT_NE(error.find(s.id.str()), std::string::npos) << error;
  EXPECT_NE(error.find("no scene spec"), std::string::npos) << error;

  Dataset no_state = *data_;
  no_state.samples[index].scene_state = SceneState();
  error = errorOf(no_state, index);
  EXPECT_NE(error.find(s.id.str()), std::string::npos) << error;
  EXPECT_NE(error.find("no scene state"), std::string::npos) << error;

  Dataset missing_object = *data_;
  const std::string dropped = missing_object.samples[index].scene_state.objects.front().name;
  missing_object.samples[index].scene_state.objects.erase(
      missing_object.samples[index].scene_state.objects.begin());
  error = errorOf(missing_object, index);
  EXPECT_NE(error.find(s.id.str()), std::string::npos) << error;
  EXPECT_NE(error.find("no pose for '" + dropped + "'"), std::string::npos) << error;

  Dataset renamed = *data_;
  renamed.samples[index].scene_state.objects.front().name = "stray_object";
  error = errorOf(renamed, index);
  EXPECT_NE(error.find("'stray_object'"), std::string::npos) << error;

  EXPECT_THROW(rebuildScene(*data_, data_->samples.size()), std::out_of_range);
}

}  // namespace
}  // namespace ftncfm::contrast
