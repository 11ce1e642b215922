#include "ftncfm_models/guide_model.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>

#include "ftncfm_models/training.h"

namespace ftncfm::models {

int64_t GuideTrainingSettings::steps() const {
  if (standard_steps <= 0) {
    throw std::invalid_argument("GuideTrainingSettings.standard_steps must be positive, got " +
                                std::to_string(standard_steps));
  }
  return guideBudgetSteps(standard_steps, fraction);
}

int64_t standardStepsFromBaseline(const std::string& full_data_json) {
  std::ifstream in(full_data_json);
  if (!in) throw std::runtime_error("cannot read the full-data results '" + full_data_json + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("'" + full_data_json + "' is not JSON: " + e.what());
  }
  if (!j.contains("train_steps") || !j["train_steps"].is_number() ||
      j["train_steps"].get<double>() < 1.0) {
    throw std::runtime_error("'" + full_data_json +
                             "' has no positive number 'train_steps' (the standard budget)");
  }
  return static_cast<int64_t>(j["train_steps"].get<double>());
}

GuideModel trainGuideModel(const Dataset& data, const GuideTrainingSettings& settings) {
  TrainingConfig config;
  config.model = settings.model;
  config.seed = settings.seed;
  config.threads = settings.threads;
  config.learning_rate = settings.learning_rate;
  config.batch_size = settings.batch_size;
  config.budget_steps = settings.steps();
  config.eval_every = config.budget_steps;  // one validation figure at the end
  config.log_every = config.budget_steps;
  config.print_progress = false;
  auto result = train(data, config);
  GuideModel guide{std::move(result.model), result.steps, result.seconds, result.final_val_loss};
  return guide;
}

}  // namespace ftncfm::models
