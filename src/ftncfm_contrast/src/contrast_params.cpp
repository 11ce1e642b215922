#include "ftncfm_contrast/contrast_params.h"

#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ftncfm_core/text_numbers.h"

namespace ftncfm::contrast {
namespace {

using Setter = std::function<void(ContrastJobParams&, const std::string&)>;

double number(const std::string& text) { return parseNumber(text); }
uint64_t count(const std::string& text) {
  const long long v = parseInteger(text);
  if (v < 0) throw std::invalid_argument("negative");
  return static_cast<uint64_t>(v);
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"dataset_path", [](auto& p, const auto& v) { p.dataset_path = v; }},
      {"model_path", [](auto& p, const auto& v) { p.model_path = v; }},
      {"output_path", [](auto& p, const auto& v) { p.output_path = v; }},
      {"lexicon_dir", [](auto& p, const auto& v) { p.lexicon_dir = v; }},
      {"beta", [](auto& p, const auto& v) { p.refinement.beta = number(v); }},
      {"normalize_delta",
       [](auto& p, const auto& v) { p.refinement.normalize_delta = parseBoolean(v); }},
      {"gamma", [](auto& p, const auto& v) { p.refinement.gamma = number(v); }},
      {"counterexamples_per_elite",
       [](auto& p, const auto& v) { p.counterexamples_per_elite = static_cast<uint32_t>(count(v)); }},
      {"language_counterexamples",
       [](auto& p, const auto& v) { p.language = languageModeFromString(v); }},
      {"seed", [](auto& p, const auto& v) { p.seed = count(v); }},
      {"render_backend", [](auto& p, const auto& v) { p.render_backend = v; }},
      {"render_width",
       [](auto& p, const auto& v) { p.render_width = static_cast<int>(count(v)); }},
      {"render_height",
       [](auto& p, const auto& v) { p.render_height = static_cast<int>(count(v)); }},
      {"threads", [](auto& p, const auto& v) { p.threads = static_cast<int>(count(v)); }},
      {"chunk_size", [](auto& p, const auto& v) { p.chunk_size = static_cast<uint32_t>(count(v)); }},
      // Templates (counterexample_template.h).
      {"scale_up", [](auto& p, const auto& v) { p.template_params.scale_up = number(v); }},
      {"scale_down", [](auto& p, const auto& v) { p.template_params.scale_down = number(v); }},
      {"min_displacement",
       [](auto& p, const auto& v) { p.template_params.min_displacement = number(v); }},
      {"clearance", [](auto& p, const auto& v) { p.template_params.clearance = number(v); }},
      {"placement_tries",
       [](auto& p, const auto& v) { p.template_params.placement_tries = static_cast<int>(count(v)); }},
      {"attempts", [](auto& p, const auto& v) { p.attempts = static_cast<int>(count(v)); }},
      // Validation (counterexample_validation.h).
      {"action_threshold",
       [](auto& p, const auto& v) { p.validation.action_threshold = number(v); }},
      {"gripper_threshold",
       [](auto& p, const auto& v) { p.validation.gripper_threshold = number(v); }},
      {"reproduce_tolerance",
       [](auto& p, const auto& v) { p.validation.reproduce_tolerance = number(v); }},
      {"gripper_reproduce_tolerance",
       [](auto& p, const auto& v) { p.validation.gripper_reproduce_tolerance = number(v); }},
      {"max_penetration",
       [](auto& p, const auto& v) { p.validation.max_penetration = number(v); }},
      {"settle_steps",
       [](auto& p, const auto& v) { p.validation.settle_steps = static_cast<int>(count(v)); }},
  };
  return table;
}

std::vector<std::string> splitList(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const auto& v : values) {
    std::stringstream in(v);
    std::string item;
    while (std::getline(in, item, ',')) {
      if (!item.empty()) out.push_back(item);
    }
  }
  return out;
}

}  // namespace

const std::vector<std::string>& contrastOptionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all{"templates"};
    for (const auto& entry : setters()) all.push_back(entry.first);
    return all;
  }();
  return names;
}

void setContrastOption(ContrastJobParams& params, const std::string& name,
                       const std::vector<std::string>& values) {
  try {
    if (name == "templates") {
      params.templates = splitList(values);
      return;
    }
    const auto setter = setters().find(name);
    if (setter == setters().end()) throw std::invalid_argument("unknown option");
    if (values.size() != 1) throw std::invalid_argument("expected one value");
    setter->second(params, values.front());
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument("option " + name + ": " + err.what());
  }
}

}  // namespace ftncfm::contrast
