#include "ftncfm_distill/coreset_options.h"

#include <functional>
#include <map>
#include <stdexcept>

#include "ftncfm_core/text_numbers.h"

namespace ftncfm {
namespace distill {
namespace {

using Setter = std::function<void(CoresetJobSpec&, const std::string&)>;

double number(const std::string& text) { return parseNumber(text); }
long long integer(const std::string& text) { return parseInteger(text); }
bool boolean(const std::string& text) { return parseBoolean(text); }

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"method", [](auto& s, const auto& v) { s.method = v; }},
      {"ratio", [](auto& s, const auto& v) { s.params.ratio = number(v); }},
      {"seed",
       [](auto& s, const auto& v) {
         const long long seed = integer(v);
         if (seed < 0) throw std::invalid_argument("negative");
         s.params.seed = static_cast<uint64_t>(seed);
       }},
      {"standardized_lr", [](auto& s, const auto& v) { s.params.standardized_lr = boolean(v); }},
      {"synthesize_images",
       [](auto& s, const auto& v) { s.params.synthesize.images = boolean(v); }},
      {"synthesize_states",
       [](auto& s, const auto& v) { s.params.synthesize.states = boolean(v); }},
      {"synthesize_actions",
       [](auto& s, const auto& v) { s.params.synthesize.actions = boolean(v); }},
      {"independent_tasks",
       [](auto& s, const auto& v) { s.params.independent_tasks = boolean(v); }},
      {"gamma", [](auto& s, const auto& v) { s.probabilities.gamma = number(v); }},
      {"probability_mapping",
       [](auto& s, const auto& v) { s.probabilities.mapping = parseProbabilityMapping(v); }},
      {"temperature", [](auto& s, const auto& v) { s.probabilities.temperature = number(v); }},
      {"weight_field", [](auto& s, const auto& v) { s.weight_field = v; }},
      {"threads", [](auto& s, const auto& v) { s.threads = static_cast<int>(integer(v)); }},
      {"device", [](auto& s, const auto& v) { s.params.device = v; }},
      {"iterations", [](auto& s, const auto& v) { s.params.max_iterations = integer(v); }},
      {"plateau_window", [](auto& s, const auto& v) { s.params.plateau_window = integer(v); }},
      {"plateau_patience", [](auto& s, const auto& v) { s.params.plateau_patience = integer(v); }},
      {"plateau_min_improvement",
       [](auto& s, const auto& v) { s.params.plateau_min_improvement = number(v); }},
      {"synthetic_batch", [](auto& s, const auto& v) { s.params.synthetic_batch = integer(v); }},
      {"real_side", [](auto& s, const auto& v) { s.params.real_side = parseRealSide(v); }},
      {"real_batch", [](auto& s, const auto& v) { s.params.real_batch = integer(v); }},
      {"init", [](auto& s, const auto& v) { s.params.init = parseSyntheticInit(v); }},
      {"init_noise_std", [](auto& s, const auto& v) { s.params.init_noise_std = number(v); }},
      {"alpha", [](auto& s, const auto& v) { s.params.loss.alpha = number(v); }},
      {"beta", [](auto& s, const auto& v) { s.params.loss.beta = number(v); }},
      {"psi_norm", [](auto& s, const auto& v) { s.params.psi.norm = parsePsiNorm(v); }},
      {"frequencies", [](auto& s, const auto& v) { s.params.psi.frequencies = integer(v); }},
      {"frequency_scale", [](auto& s, const auto& v) { s.params.psi.frequency_scale = number(v); }},
      {"synthetic_lr", [](auto& s, const auto& v) { s.params.synthetic_lr = number(v); }},
      {"synthetic_schedule",
       [](auto& s, const auto& v) { s.params.synthetic_schedule.kind = parseLrSchedule(v); }},
      {"psi_lr", [](auto& s, const auto& v) { s.params.psi_lr = number(v); }},
      {"psi_momentum", [](auto& s, const auto& v) { s.params.psi_momentum = number(v); }},
      {"psi_schedule",
       [](auto& s, const auto& v) { s.params.psi_schedule.kind = parseLrSchedule(v); }},
      {"feature_chunk", [](auto& s, const auto& v) { s.params.feature_chunk = integer(v); }},
      {"checkpoint_every", [](auto& s, const auto& v) { s.params.checkpoint_every = integer(v); }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& coresetOptionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& entry : setters()) all.push_back(entry.first);
    return all;
  }();
  return names;
}

void setCoresetOption(CoresetJobSpec& spec, const std::string& name, const std::string& value) {
  const auto setter = setters().find(name);
  if (setter == setters().end()) throw std::invalid_argument("unknown option " + name);
  try {
    setter->second(spec, value);
  } catch (const std::logic_error& error) {  // std::stod & co., parse*(): invalid_argument
    throw std::invalid_argument("option " + name + ": bad value '" + value + "' (" + error.what() +
                                ")");
  }
}

}  // namespace distill
}  // namespace ftncfm
