// The Python reference (src/tools/ncfm_reference.py on Debian's python3-torch) computes the same
// loss, gradients and loop as the C++ library on the same inputs, exchanged through JSON files.
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftncfm_distill/cf_loss.h"
#include "ftncfm_distill/distiller.h"
#include "ftncfm_distill/state_features.h"

namespace ftncfm {
namespace distill {
namespace {

const char* kPython = "/usr/bin/python3";

// Probed once per process (importing torch costs seconds).
bool pythonHasTorch() {
  static const bool has_torch = [] {
    const std::string probe = std::string(kPython) + " -c 'import torch' > /dev/null 2>&1";
    return std::system(probe.c_str()) == 0;
  }();
  return has_torch;
}

class PythonReference : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!pythonHasTorch()) {
      GTEST_SKIP() << kPython << " cannot import torch (Debian's python3-torch is not installed)";
    }
    dir_ = std::filesystem::temp_directory_path() /
           ("ftncfm_distill_python_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

 public:
  nlohmann::json runReference(const std::string& command, const nlohmann::json& input) {
    const std::string in = (dir_ / (command + "_in.json")).string();
    const std::string out = (dir_ / (command + "_out.json")).string();
    std::ofstream(in) << input.dump();
    const std::string line = std::string(kPython) + " " + NCFM_REFERENCE_PY + " " + command +
                             " --input " + in + " --output " + out;
    EXPECT_EQ(std::system(line.c_str()), 0) << line;
    std::ifstream stream(out);
    return nlohmann::json::parse(stream);
  }

 private:
  std::filesystem::path dir_;
};

nlohmann::json toJson(const at::Tensor& tensor) {
  const at::Tensor t = tensor.detach().to(at::kDouble).contiguous();
  if (t.dim() == 1)
    return std::vector<double>(t.data_ptr<double>(), t.data_ptr<double>() + t.numel());
  nlohmann::json rows = nlohmann::json::array();
  for (int64_t i = 0; i < t.size(0); ++i) rows.push_back(toJson(t[i]));
  return rows;
}

at::Tensor fromJson(const nlohmann::json& json, at::ScalarType type) {
  std::vector<double> values;
  std::vector<int64_t> shape = {static_cast<int64_t>(json.size())};
  if (json.at(0).is_array()) {
    shape.push_back(static_cast<int64_t>(json.at(0).size()));
    for (const auto& row : json) {
      for (double v : row) values.push_back(v);
    }
  } else {
    for (double v : json) values.push_back(v);
  }
  return at::tensor(values, at::kDouble).view(shape).to(type);
}

double maxAbsDiff(const at::Tensor& a, const at::Tensor& b) {
  return (a.to(at::kDouble) - b.to(at::kDouble)).abs().max().item<double>();
}

TEST_F(PythonReference, LossTermsAndGradientsEqualTheCppOnes) {
  at::Generator g = at::detail::createCPUGenerator(31);
  const at::Tensor real = at::randn({64, 10}, g, at::kDouble);
  const at::Tensor p = at::rand({64}, g, at::kDouble).pow(2) + 0.01;
  const at::Tensor synthetic = at::randn({7, 10}, g, at::kDouble);
  const at::Tensor t = at::randn({48, 10}, g, at::kDouble);
  const nlohmann::json input = {
      {"real", toJson(real)}, {"p", toJson(p)},   {"synthetic", toJson(synthetic)},
      {"t", toJson(t)},       {"real_batch", 40}, {"sample_seed", 77}};
  const nlohmann::json reference = runReference("loss", input);

  for (const auto& [name, type, tolerance] :
       {std::tuple{"float64", at::kDouble, 1e-12}, std::tuple{"float32", at::kFloat, 2e-6}}) {
    SCOPED_TRACE(name);
    const nlohmann::json& py = reference.at(name);
    const at::Tensor r = real.to(type);
    const at::Tensor w = p.to(type);
    const at::Tensor s = synthetic.to(type).detach().clone().requires_grad_(true);
    const at::Tensor f = t.to(type).detach().clone().requires_grad_(true);
    const at::Tensor loss = weightedCfLoss(r, w, s, f);
    loss.backward();
    EXPECT_NEAR(loss.item<double>(), py.at("weighted").get<double>(), tolerance);
    EXPECT_NEAR(plainCfLoss(r, s.detach(), f.detach()).item<double>(), py.at("plain").get<double>(),
                tolerance);
    EXPECT_NEAR(sampledCfLoss(r, w, s.detach(), f.detach(), 40, at::detail::createCPUGenerator(77))
                    .item<double>(),
                py.at("sampled").get<double>(), tolerance);
    const CfTerms terms =
        cfTerms(characteristicFunction(normalizeFeatures(r), f.detach(), normalizeProbabilities(w)),
                characteristicFunction(normalizeFeatures(s.detach()), f.detach()));
    EXPECT_LT(maxAbsDiff(terms.amp, fromJson(py.at("amp"), type)), tolerance);
    EXPECT_LT(maxAbsDiff(terms.pha, fromJson(py.at("pha"), type)), tolerance);
    EXPECT_LT(maxAbsDiff(s.grad(), fromJson(py.at("grad_synthetic"), type)), 10 * tolerance);
    EXPECT_LT(maxAbsDiff(f.grad(), fromJson(py.at("grad_t"), type)), 10 * tolerance);
  }
}

void loopMatches(PythonReference& test, const DistillParams& params) {
  const int64_t dim = 6;
  std::vector<RealTaskData> tasks;
  nlohmann::json states = nlohmann::json::array();
  nlohmann::json probabilities = nlohmann::json::array();
  for (int64_t k = 0; k < 2; ++k) {
    at::Generator g = at::detail::createCPUGenerator(40 + k);
    const int64_t n = k == 0 ? 80 : 30;
    RealTaskData task;
    task.task_index = k;
    task.images = at::zeros({n, 3, 1, 1});
    task.states = at::randn({n, dim}, g);
    task.actions = at::zeros({n, 1});
    task.probabilities = at::rand({n}, g) + 0.05;
    for (int64_t i = 0; i < n; ++i)
      task.ids.push_back(std::to_string(k) + "/0/" + std::to_string(i));
    states.push_back(toJson(task.states));
    probabilities.push_back(toJson(task.probabilities));
    tasks.push_back(task);
  }
  const int64_t iterations = 6;
  const nlohmann::json input = {{"params", nlohmann::json::parse(paramsJson(params))},
                                {"real_states", states},
                                {"p", probabilities},
                                {"iterations", iterations}};
  const nlohmann::json reference = test.runReference("loop", input);

  StateFeatures network(dim);
  Distiller distiller(network, tasks, params);
  EXPECT_EQ(distiller.budgets(), reference.at("budgets").get<std::vector<int64_t>>());
  const auto losses = reference.at("losses").get<std::vector<double>>();
  for (int64_t i = 0; i < iterations; ++i) {
    EXPECT_NEAR(distiller.step(), losses[i], 1e-5 * std::max(1.0, losses[i])) << "iteration " << i;
  }
  // float32 sums in another order (the C++ CF has a hand-written backward, Python uses autograd)
  // differ by ~1e-7 relative; Adam divides by sqrt(v), so an element with a near-zero gradient can
  // move by up to lr times that difference, hence 1e-4 on the states after 6 steps of lr 0.01.
  for (size_t k = 0; k < tasks.size(); ++k) {
    EXPECT_LT(maxAbsDiff(distiller.synthetic()[k].states,
                         fromJson(reference.at("synthetic_states").at(k), at::kFloat)),
              1e-4)
        << "task " << k;
  }
  const std::vector<at::Tensor> psi = distiller.psi().parameters();
  ASSERT_EQ(psi.size(), reference.at("psi").size());
  for (size_t i = 0; i < psi.size(); ++i) {
    EXPECT_LT(maxAbsDiff(psi[i], fromJson(reference.at("psi").at(i), at::kFloat)), 1e-5)
        << "psi parameter " << i;
  }
}

TEST_F(PythonReference, LoopEqualsTheCppLoopWeighted) {
  DistillParams params;
  params.ratio = 0.2;  // budgets 16 and 6: the first task draws synthetic minibatches of 8
  params.seed = 3;
  params.max_iterations = 20;
  params.synthetic_batch = 8;
  params.psi.frequencies = 64;
  params.synthetic_weight_decay = 0.01;
  loopMatches(*this, params);
}

TEST_F(PythonReference, LoopEqualsTheCppLoopSampledBatchNormStep) {
  DistillParams params;
  params.ratio = 0.2;
  params.seed = 4;
  params.max_iterations = 20;
  params.synthetic_batch = 8;
  params.real_side = RealSide::kSampled;
  params.real_batch = 32;
  params.psi.norm = PsiNorm::kBatchNorm;
  params.psi.frequencies = 64;
  params.psi.frequency_scale = 2.0;
  params.synthetic_schedule.kind = LrSchedule::kStep;
  params.synthetic_schedule.step_size = 2;
  loopMatches(*this, params);
}

}  // namespace
}  // namespace distill
}  // namespace ftncfm
