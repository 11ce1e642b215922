// The Python port of PolicyNet's forward (bench/policy_net.py, used by influence_bench) computes
// the C++ forward: max abs difference < 1e-5 on an exported batch, for the default ModelConfig
// (fails when the C++ default encoder changes to one the port does not implement, or its
// computation changes) and for every encoder the port implements; and a perturbed weight is caught.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_core/toy_dataset.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/policy_export.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/training.h"

#ifndef FTNCFM_POLICY_NET_PY
#error "FTNCFM_POLICY_NET_PY (path of bench/policy_net.py) must be defined by CMake"
#endif

namespace ftncfm::models {
namespace {

struct Run {
  int status = -1;
  std::string output;
};

Run runParity(const std::vector<std::string>& dirs) {
  std::string command = "/usr/bin/python3 '" FTNCFM_POLICY_NET_PY "' --parity";
  for (const auto& dir : dirs) command += " '" + dir + "'";
  command += " 2>&1";
  Run run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
  run.status = pclose(pipe);
  return run;
}

class PythonPortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ToyDatasetOptions options;
    options.episodes = 3;
    options.steps_per_episode = 4;
    options.image_size = ModelConfig{}.image_width;  // the model's own size (no resize path)
    options.validation_episodes = 1;
    data_ = makeToyDataset(options);
    for (size_t i = 0; i < data_.samples.size(); ++i) all_.push_back(i);
  }

  // A few large steps first: a fresh network's small weights make its output nearly independent
  // of the image, and a wrong port could then still agree within 1e-5.
  std::string exportModel(const ModelConfig& config, const std::string& name) {
    TrainingConfig training;
    training.model = config;
    training.seed = 11;
    training.learning_rate = 1e-2;
    training.batch_size = 8;
    training.budget_steps = 15;
    training.print_progress = false;
    PolicyModel model = train(data_, training).model;
    const std::string dir = (dir_ / name).string();
    exportPolicyForPython(model, data_, all_, dir);
    return dir;
  }

  test::TempDir tmp_{"python_port", test::TempDir::kPerTest};
  std::filesystem::path dir_ = tmp_.path();
  Dataset data_;
  std::vector<size_t> all_;
};

TEST_F(PythonPortTest, DefaultModelForwardMatchesCpp) {
  const auto run = runParity({exportModel(ModelConfig{}, "default")});
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("parity ok"), std::string::npos) << run.output;
}

TEST_F(PythonPortTest, EveryPortedEncoderMatchesCpp) {
  std::vector<std::string> dirs;
  for (const std::string encoder : {"cnn_patches", "cnn_keypoints", "film_keypoints"}) {
    ModelConfig config;
    config.image_encoder = encoder;
    config.state_dim = 1;  // validate() needs the data-derived sizes; forData sets the real ones
    config.action_dim = 1;
    config.vocabulary_size = 2;
    try {
      config.validate();
    } catch (const std::invalid_argument&) {
      continue;  // not an encoder of this C++ build
    }
    dirs.push_back(exportModel(config, encoder));
    if (encoder == "film_keypoints") {
      config.film_condition = "ordered";
      dirs.push_back(exportModel(config, "film_keypoints_ordered"));
    }
  }
  ASSERT_GE(dirs.size(), 3u);
  const auto run = runParity(dirs);  // one Python start for all
  EXPECT_EQ(run.status, 0) << run.output;
  size_t ok = 0;
  for (size_t at = run.output.find("parity ok"); at != std::string::npos;
       at = run.output.find("parity ok", at + 1)) {
    ++ok;
  }
  EXPECT_EQ(ok, dirs.size()) << run.output;
}

TEST_F(PythonPortTest, PerturbedWeightFailsTheCheck) {
  const std::string dir = exportModel(ModelConfig{}, "perturbed");
  // The last parameter is the action head's output bias: every output moves by 1e-3.
  std::fstream params(dir + "/params.f32", std::ios::in | std::ios::out | std::ios::binary);
  params.seekg(-static_cast<std::streamoff>(sizeof(float)), std::ios::end);
  float last = 0.0f;
  params.read(reinterpret_cast<char*>(&last), sizeof last);
  last += 1e-3f;
  params.seekp(-static_cast<std::streamoff>(sizeof(float)), std::ios::end);
  params.write(reinterpret_cast<const char*>(&last), sizeof last);
  params.close();
  const auto run = runParity({dir});
  EXPECT_NE(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("PARITY FAILED"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace ftncfm::models
