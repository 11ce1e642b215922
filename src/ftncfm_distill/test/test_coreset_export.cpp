// The coreset bag round trip: export, ingest with the project's ingest (no resize), get the
// synthetic tensors back within the quantization step, with the right count and tasks.
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/coreset_export.h"
#include "ftncfm_distill/real_data.h"
#include "ftncfm_distill/sample_weights.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "weights_fixture.h"

namespace ftncfm::distill {
namespace {

namespace fs = std::filesystem;

ingest::IngestResult ingestCoreset(const std::string& bag, const Dataset& source, int size) {
  ingest::IngestParams params;
  params.bag_paths = {bag};
  params.segmentation = ingest::Segmentation::kMarkers;
  params.image_width = size;  // the coreset is at the model's input size: no resize
  params.image_height = size;
  params.joint_names = source.state_names;
  params.action_names = source.action_names;
  params.action_rate_hz = source.control_rate_hz;
  return ingest::ingestBags(params);
}

std::map<std::string, const Sample*> byId(const Dataset& data) {
  std::map<std::string, const Sample*> out;
  for (const Sample& s : data.samples) out[s.id.str()] = &s;
  return out;
}

class CoresetExportTest : public ::testing::Test {
 protected:
  CoresetExportTest() : dir_("distill_export", ftncfm::test::TempDir::kPerTest) {
    data_ = ftncfm::test::tinyTwoTaskDataset();
    test::writeWeightsFile(dir_.file("influence.json"), data_, datasetId(data_), test::testScore);
    weights_ = readSampleWeights(dir_.file("influence.json"));
    RealDataOptions options;
    options.image_width = options.image_height = 16;
    options.weighting = RealWeighting::kWeights;
    options.weights = &weights_;
    real_ = buildRealTasks(data_, options);
  }

  // A synthetic set as the distiller leaves it: free-valued pixels in [0, 1], unbounded states
  // and actions, nearest real rows.
  std::vector<DistilledTask> synthetic(const std::vector<int64_t>& sizes) {
    at::Generator generator = at::detail::createCPUGenerator(1234);
    std::vector<DistilledTask> tasks;
    for (size_t t = 0; t < sizes.size(); ++t) {
      DistilledTask task;
      SyntheticTask& s = task.synthetic;
      s.task_index = static_cast<int64_t>(t);
      s.task = real_.tasks[t].task;
      s.instruction = real_.tasks[t].instruction;
      s.images = at::rand({sizes[t], 3, 16, 16}, generator);
      s.states = at::randn({sizes[t], 2}, generator) * 3.0;
      s.actions = at::randn({sizes[t], 2}, generator);
      for (int64_t i = 0; i < sizes[t]; ++i) {
        s.init_rows.push_back(i);
        task.nearest_rows.push_back(2 * i + 1);
        task.nearest_ids.push_back(real_.tasks[t].ids[static_cast<size_t>(2 * i + 1)]);
        task.nearest_distances.push_back(0.1 * static_cast<double>(i));
      }
      tasks.push_back(std::move(task));
    }
    return tasks;
  }

  ftncfm::test::TempDir dir_;
  Dataset data_;
  SampleWeights weights_;
  RealTaskSet real_;
};

TEST(CoresetExport, QuantizeRoundsAndClamps) {
  at::Tensor chw = at::zeros({3, 1, 2});
  chw[0][0][0] = 0.5;    // 127.5 -> 128
  chw[1][0][0] = 1.5;    // clamped to 255
  chw[2][0][0] = -0.25;  // clamped to 0
  chw[0][0][1] = 10.4 / 255.0;
  const Image image = quantizeImage(chw);
  ASSERT_EQ(image.width, 2);
  ASSERT_EQ(image.height, 1);
  EXPECT_EQ(image.pixel(0, 0)[0], 128);
  EXPECT_EQ(image.pixel(0, 0)[1], 255);
  EXPECT_EQ(image.pixel(0, 0)[2], 0);
  EXPECT_EQ(image.pixel(1, 0)[0], 10);
  EXPECT_THROW(quantizeImage(at::zeros({1, 2, 2})), std::invalid_argument);
}

TEST_F(CoresetExportTest, SyntheticSetRoundTripsThroughIngest) {
  const std::vector<DistilledTask> tasks = synthetic({3, 2});
  const Coreset coreset = coresetFromDistilled(tasks, real_, "coreset");
  ASSERT_EQ(coreset.samples.size(), 5u);
  CoresetManifest manifest;
  manifest.method = "ftncfm";
  manifest.ratio = 0.2;
  manifest.seed = 42;
  manifest.dataset_id = datasetId(data_);
  manifest.tasks = {real_.tasks[0].task, real_.tasks[1].task};
  manifest.budgets = {3, 2};
  manifest.status = "iteration_cap";
  const std::string out = dir_.file("out");
  exportCoreset(out, "coreset", coreset, data_.state_names, manifest);
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "coreset.bag" || name == "manifest.json") << "left behind: " << name;
  }

  const ingest::IngestResult ingested = ingestCoreset(out + "/coreset.bag", data_, 16);
  EXPECT_TRUE(ingested.report.skipped.empty());
  const Dataset& back = ingested.dataset;
  ASSERT_EQ(back.samples.size(), 5u);
  EXPECT_EQ(back.state_names, data_.state_names);
  const auto samples = byId(back);
  size_t k = 0;
  size_t per_task[2] = {0, 0};
  for (const DistilledTask& task : tasks) {
    const SyntheticTask& s = task.synthetic;
    for (int64_t i = 0; i < s.size(); ++i, ++k) {
      const std::string id = "coreset/" + std::to_string(k) + "/0";
      ASSERT_EQ(samples.count(id), 1u) << id;
      const Sample& got = *samples.at(id);
      EXPECT_EQ(got.task, s.task);
      EXPECT_EQ(got.obs.instruction, s.instruction);
      ++per_task[s.task_index];
      ASSERT_EQ(got.obs.image.width, 16);
      ASSERT_EQ(got.obs.image.height, 16);
      // HWC uint8 back to [3, H, W] in [0, 1]: within the quantization step of the tensor.
      const at::Tensor pixels =
          at::from_blob(const_cast<uint8_t*>(got.obs.image.rgb.data()), {16, 16, 3}, at::kByte)
              .permute({2, 0, 1})
              .to(at::kFloat)
              .div(255.0);
      EXPECT_LE((pixels - s.images[i]).abs().max().item<double>(), 1.0 / 255.0);
      EXPECT_LE((pixels - s.images[i]).abs().max().item<double>(), 0.5 / 255.0 + 1e-6);
      ASSERT_EQ(got.obs.state.size(), 2u);
      ASSERT_EQ(got.action.size(), 2u);
      for (int64_t d = 0; d < 2; ++d) {
        EXPECT_EQ(got.obs.state[static_cast<size_t>(d)], s.states[i][d].item<float>());
        EXPECT_EQ(got.action[static_cast<size_t>(d)], s.actions[i][d].item<float>());
      }
    }
  }
  EXPECT_EQ(per_task[0], 3u);
  EXPECT_EQ(per_task[1], 2u);

  // The manifest: parameters and, per sample, task, weight, nearest real sample and distance.
  std::ifstream in(out + "/manifest.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc.at("format"), "ftncfm_coreset_manifest");
  EXPECT_EQ(doc.at("method"), "ftncfm");
  EXPECT_EQ(doc.at("ratio"), 0.2);
  EXPECT_EQ(doc.at("seed"), 42);
  EXPECT_EQ(doc.at("synthetic_phrasing"), "init_real_sample");
  EXPECT_EQ(doc.at("dataset").at("id"), datasetId(data_));
  EXPECT_EQ(doc.at("bag"), "coreset.bag");
  EXPECT_EQ(doc.at("sample_count"), 5);
  ASSERT_EQ(doc.at("samples").size(), 5u);
  const auto& second = doc.at("samples")[1];
  EXPECT_EQ(second.at("id"), "coreset/1/0");
  EXPECT_EQ(second.at("task"), real_.tasks[0].task);
  EXPECT_EQ(second.at("nearest_real_id"), real_.tasks[0].ids[3]);
  EXPECT_DOUBLE_EQ(second.at("nearest_real_distance").get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(second.at("weight").get<double>(), real_.weights[0][3]);
  EXPECT_NEAR(second.at("probability").get<double>(),
              real_.tasks[0].probabilities[3].item<double>(), 1e-12);
  EXPECT_EQ(second.at("init_real_id"), real_.tasks[0].ids[1]);
}

TEST_F(CoresetExportTest, EverySampleKeepsThePhrasingOfTheRealSampleItStandsFor) {
  // The recordings phrase a task several ways: give every other sample a second phrasing.
  Dataset data = data_;
  for (size_t i = 0; i < data.samples.size(); i += 2) data.samples[i].obs.instruction += " now";
  RealDataOptions options;
  options.image_width = options.image_height = 16;
  options.weighting = RealWeighting::kUniform;
  const RealTaskSet real = buildRealTasks(data, options);
  ASSERT_EQ(real.tasks.size(), real_.tasks.size());
  std::vector<DistilledTask> tasks = synthetic({4, 3});
  tasks[1].synthetic.init_rows.clear();  // as a Gaussian init leaves it: the nearest row decides
  const Coreset coreset = coresetFromDistilled(tasks, real, "coreset");
  ASSERT_EQ(coreset.samples.size(), 7u);
  std::vector<std::string> expected;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const DistilledTask& task = tasks[t];
    for (int64_t i = 0; i < task.synthetic.size(); ++i) {
      const int64_t row = task.synthetic.init_rows.empty()
                              ? task.nearest_rows[static_cast<size_t>(i)]
                              : task.synthetic.init_rows[static_cast<size_t>(i)];
      expected.push_back(real.tasks[t].row_instructions[static_cast<size_t>(row)]);
    }
  }
  std::set<std::string> first_task(expected.begin(), expected.begin() + 4);
  EXPECT_EQ(first_task.size(), 2u) << "the test needs both phrasings among task 0's samples";
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(coreset.samples[k].obs.instruction, expected[k]) << "sample " << k;
    EXPECT_EQ(coreset.entries[k].instruction, expected[k]) << "manifest entry " << k;
  }
  // And through the bag: what training reads.
  const std::string out = dir_.file("phrasings");
  exportCoreset(out, "coreset", coreset, data.state_names, CoresetManifest{});
  const Dataset ingested = ingestCoreset(out + "/coreset.bag", data, 16).dataset;
  const auto back = byId(ingested);
  for (size_t k = 0; k < expected.size(); ++k) {
    const std::string id = "coreset/" + std::to_string(k) + "/0";
    ASSERT_EQ(back.count(id), 1u) << id;
    EXPECT_EQ(back.at(id)->obs.instruction, expected[k]) << id;
  }
}

TEST_F(CoresetExportTest, SelectedRealSamplesRoundTripExactly) {
  const Coreset coreset = coresetFromSelection(data_, real_, {{0, 5}, {2}}, "coreset");
  ASSERT_EQ(coreset.samples.size(), 3u);
  EXPECT_EQ(coreset.entries[1].nearest_id, real_.tasks[0].ids[5]);
  EXPECT_EQ(coreset.entries[1].nearest_distance, 0.0);
  const std::string out = dir_.file("selection");
  exportCoreset(out, "coreset", coreset, data_.state_names, CoresetManifest{});
  const Dataset back = ingestCoreset(out + "/coreset.bag", data_, 16).dataset;
  ASSERT_EQ(back.samples.size(), 3u);
  const auto samples = byId(back);
  const Sample& source = data_.samples[real_.indices[1][2]];
  const Sample& got = *samples.at("coreset/2/0");
  EXPECT_EQ(got.task, source.task);
  EXPECT_EQ(got.obs.instruction, source.obs.instruction);
  EXPECT_EQ(got.obs.image.rgb, source.obs.image.rgb);
  EXPECT_EQ(got.obs.state, source.obs.state);
  EXPECT_EQ(got.action, source.action);
}

TEST_F(CoresetExportTest, BadInputsAreRefusedAndLeaveNothing) {
  // The bag writer's refusals (tested in ftncfm_ingest) leave neither a bag nor a manifest.
  const std::string out = dir_.file("bad");
  EXPECT_THROW(exportCoreset(out, "coreset", Coreset{}, data_.state_names, CoresetManifest{}),
               std::invalid_argument);
  Coreset wrong = coresetFromSelection(data_, real_, {{0}, {}}, "coreset");
  wrong.samples[0].obs.state.push_back(1.0f);
  EXPECT_THROW(exportCoreset(out, "coreset", wrong, data_.state_names, CoresetManifest{}),
               std::invalid_argument);
  EXPECT_THROW(exportCoreset(out, "a/b", wrong, data_.state_names, CoresetManifest{}),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(out + "/coreset.bag"));
  EXPECT_FALSE(fs::exists(out + "/manifest.json"));
  // A cancelled run has no nearest samples: no coreset.
  std::vector<DistilledTask> tasks = synthetic({2});
  tasks[0].nearest_rows.clear();
  EXPECT_THROW(coresetFromDistilled(tasks, real_, "coreset"), std::invalid_argument);
  EXPECT_THROW(coresetFromSelection(data_, real_, {{100}, {}}, "coreset"), std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm::distill
