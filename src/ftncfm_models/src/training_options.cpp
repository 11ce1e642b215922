#include "ftncfm_models/training_options.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ftncfm_core/text_numbers.h"

namespace ftncfm::models {
namespace {

using Setter = std::function<void(TrainingRunOptions&, const std::string&)>;

// The whole text is the number, finite (text_numbers.h): "12abc", "5.5" for a count, "nan" and
// "inf" are refused, not read as 12, 5 or a run that trains to NaN.
double number(const std::string& text) { return parseNumber(text); }
int64_t count(const std::string& text) { return parseInteger(text); }

int integer(const std::string& text) {
  const long long value = parseInteger(text);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    throw std::out_of_range("out of range");
  }
  return static_cast<int>(value);
}

uint64_t seedValue(const std::string& text) {
  // std::stoull would read "-1" as 2^64 - 1.
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
    throw std::invalid_argument("not a seed (an integer >= 0)");
  }
  return std::stoull(text);
}

std::vector<int> intList(const std::string& text) {
  std::vector<int> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) values.push_back(integer(item));
  return values;
}

bool switchValue(const std::string& text) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw std::invalid_argument("not true/false");
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"threads", [](auto& o, const auto& v) { o.config.threads = integer(v); }},
      {"seed", [](auto& o, const auto& v) { o.config.seed = seedValue(v); }},
      {"lr", [](auto& o, const auto& v) { o.config.learning_rate = number(v); }},
      {"weight_decay", [](auto& o, const auto& v) { o.config.weight_decay = number(v); }},
      {"batch", [](auto& o, const auto& v) { o.config.batch_size = integer(v); }},
      {"max_steps", [](auto& o, const auto& v) { o.config.max_steps = count(v); }},
      {"eval_every", [](auto& o, const auto& v) { o.config.eval_every = count(v); }},
      {"patience", [](auto& o, const auto& v) { o.config.patience = integer(v); }},
      {"min_improvement",
       [](auto& o, const auto& v) { o.config.min_relative_improvement = number(v); }},
      {"lr_decays", [](auto& o, const auto& v) { o.config.lr_decays = integer(v); }},
      {"lr_decay_factor", [](auto& o, const auto& v) { o.config.lr_decay_factor = number(v); }},
      {"lr_decay_latest_step",
       [](auto& o, const auto& v) { o.config.lr_decay_latest_step = count(v); }},
      {"budget_steps", [](auto& o, const auto& v) { o.config.budget_steps = count(v); }},
      {"guide_of", [](auto& o, const auto& v) { o.guide_of = count(v); }},
      {"guide_fraction", [](auto& o, const auto& v) { o.guide_fraction = number(v); }},
      {"augment_shift", [](auto& o, const auto& v) { o.config.augment_shift_pixels = integer(v); }},
      {"restore_best", [](auto& o, const auto& v) { o.config.restore_best = switchValue(v); }},
      {"log_every", [](auto& o, const auto& v) { o.config.log_every = count(v); }},
      {"checkpoint_every", [](auto& o, const auto& v) { o.config.checkpoint_every = count(v); }},
      {"image_encoder", [](auto& o, const auto& v) { o.config.model.image_encoder = v; }},
      {"image_size",
       [](auto& o, const auto& v) {
         o.config.model.image_width = o.config.model.image_height = integer(v);
       }},
      {"cnn_channels", [](auto& o, const auto& v) { o.config.model.cnn_channels = intList(v); }},
      {"cnn_strides", [](auto& o, const auto& v) { o.config.model.cnn_strides = intList(v); }},
      {"coordinate_channels",
       [](auto& o, const auto& v) { o.config.model.coordinate_channels = switchValue(v); }},
      {"keypoints", [](auto& o, const auto& v) { o.config.model.keypoints = integer(v); }},
      {"film_condition", [](auto& o, const auto& v) { o.config.model.film_condition = v; }},
      {"d_model", [](auto& o, const auto& v) { o.config.model.d_model = integer(v); }},
      {"heads", [](auto& o, const auto& v) { o.config.model.heads = integer(v); }},
      {"layers", [](auto& o, const auto& v) { o.config.model.layers = integer(v); }},
      {"feedforward", [](auto& o, const auto& v) { o.config.model.feedforward = integer(v); }},
      {"dropout", [](auto& o, const auto& v) { o.config.model.dropout = number(v); }},
      {"max_tokens",
       [](auto& o, const auto& v) { o.config.model.max_instruction_tokens = integer(v); }},
      {"action_hidden", [](auto& o, const auto& v) { o.config.model.action_hidden = integer(v); }},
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
  } catch (const std::logic_error& error) {  // invalid_argument / out_of_range
    throw std::invalid_argument("training option " + name + ": bad value '" + value + "' (" +
                                error.what() + ")");
  }
}

}  // namespace ftncfm::models
