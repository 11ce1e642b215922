#include "ftncfm_models/training_options.h"

#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ftncfm::models {
namespace {

using Setter = std::function<void(TrainingRunOptions&, const std::string&)>;

std::vector<int> intList(const std::string& text) {
  std::vector<int> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) values.push_back(std::stoi(item));
  return values;
}

bool switchValue(const std::string& text) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw std::invalid_argument("not true/false");
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"threads", [](auto& o, const auto& v) { o.config.threads = std::stoi(v); }},
      {"seed", [](auto& o, const auto& v) { o.config.seed = std::stoull(v); }},
      {"lr", [](auto& o, const auto& v) { o.config.learning_rate = std::stod(v); }},
      {"weight_decay", [](auto& o, const auto& v) { o.config.weight_decay = std::stod(v); }},
      {"batch", [](auto& o, const auto& v) { o.config.batch_size = std::stoi(v); }},
      {"max_steps", [](auto& o, const auto& v) { o.config.max_steps = std::stoll(v); }},
      {"eval_every", [](auto& o, const auto& v) { o.config.eval_every = std::stoll(v); }},
      {"patience", [](auto& o, const auto& v) { o.config.patience = std::stoi(v); }},
      {"min_improvement",
       [](auto& o, const auto& v) { o.config.min_relative_improvement = std::stod(v); }},
      {"lr_decays", [](auto& o, const auto& v) { o.config.lr_decays = std::stoi(v); }},
      {"lr_decay_factor",
       [](auto& o, const auto& v) { o.config.lr_decay_factor = std::stod(v); }},
      {"lr_decay_latest_step",
       [](auto& o, const auto& v) { o.config.lr_decay_latest_step = std::stoll(v); }},
      {"budget_steps", [](auto& o, const auto& v) { o.config.budget_steps = std::stoll(v); }},
      {"guide_of", [](auto& o, const auto& v) { o.guide_of = std::stoll(v); }},
      {"guide_fraction", [](auto& o, const auto& v) { o.guide_fraction = std::stod(v); }},
      {"augment_shift",
       [](auto& o, const auto& v) { o.config.augment_shift_pixels = std::stoi(v); }},
      {"log_every", [](auto& o, const auto& v) { o.config.log_every = std::stoll(v); }},
      {"checkpoint_every",
       [](auto& o, const auto& v) { o.config.checkpoint_every = std::stoll(v); }},
      {"image_encoder", [](auto& o, const auto& v) { o.config.model.image_encoder = v; }},
      {"image_size",
       [](auto& o, const auto& v) {
         o.config.model.image_width = o.config.model.image_height = std::stoi(v);
       }},
      {"cnn_channels", [](auto& o, const auto& v) { o.config.model.cnn_channels = intList(v); }},
      {"cnn_strides", [](auto& o, const auto& v) { o.config.model.cnn_strides = intList(v); }},
      {"coordinate_channels",
       [](auto& o, const auto& v) { o.config.model.coordinate_channels = switchValue(v); }},
      {"keypoints", [](auto& o, const auto& v) { o.config.model.keypoints = std::stoi(v); }},
      {"film_condition", [](auto& o, const auto& v) { o.config.model.film_condition = v; }},
      {"d_model", [](auto& o, const auto& v) { o.config.model.d_model = std::stoi(v); }},
      {"heads", [](auto& o, const auto& v) { o.config.model.heads = std::stoi(v); }},
      {"layers", [](auto& o, const auto& v) { o.config.model.layers = std::stoi(v); }},
      {"feedforward", [](auto& o, const auto& v) { o.config.model.feedforward = std::stoi(v); }},
      {"dropout", [](auto& o, const auto& v) { o.config.model.dropout = std::stod(v); }},
      {"max_tokens",
       [](auto& o, const auto& v) { o.config.model.max_instruction_tokens = std::stoi(v); }},
      {"action_hidden",
       [](auto& o, const auto& v) { o.config.model.action_hidden = std::stoi(v); }},
  };
  return table;
}

}  // namespace

TrainingConfig TrainingRunOptions::resolved() const {
  TrainingConfig resolved_config = config;
  if (guide_of < 0) throw std::invalid_argument("guide_of must not be negative");
  if (guide_of > 0) resolved_config.budget_steps = guideBudgetSteps(guide_of, guide_fraction);
  resolved_config.validate();
  return resolved_config;
}

const std::vector<std::string>& trainingOptionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& entry : setters()) all.push_back(entry.first);
    return all;
  }();
  return names;
}

void setTrainingOption(TrainingRunOptions& options, const std::string& name,
                       const std::string& value) {
  const auto setter = setters().find(name);
  if (setter == setters().end()) throw std::invalid_argument("unknown training option " + name);
  try {
    setter->second(options, value);
  } catch (const std::logic_error&) {  // std::stoi & co. throw invalid_argument / out_of_range
    throw std::invalid_argument("training option " + name + ": bad value '" + value + "'");
  }
}

}  // namespace ftncfm::models
