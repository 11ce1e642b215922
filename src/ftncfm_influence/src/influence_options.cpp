#include "ftncfm_influence/influence_options.h"

#include <functional>
#include <map>
#include <stdexcept>

#include "ftncfm_core/text_numbers.h"

namespace ftncfm::influence {
namespace {

using Setter = std::function<void(InfluenceJobParams&, const std::string&)>;

double number(const std::string& text) { return parseNumber(text); }
long long integer(const std::string& text) { return parseInteger(text); }

uint32_t count(const std::string& text) {
  const long long value = integer(text);
  if (value < 0 || value > 0xffffffffLL) throw std::invalid_argument("out of range");
  return static_cast<uint32_t>(value);
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"lissa/depth", [](auto& p, const auto& v) { p.lissa.depth = integer(v); }},
      {"lissa/damping", [](auto& p, const auto& v) { p.lissa.damping = number(v); }},
      {"lissa/minibatch_size", [](auto& p, const auto& v) { p.lissa.minibatch_size = integer(v); }},
      {"lissa/repeats", [](auto& p, const auto& v) { p.lissa.repeats = integer(v); }},
      {"lissa/scale", [](auto& p, const auto& v) { p.lissa.scale = number(v); }},
      {"lissa/scale_margin", [](auto& p, const auto& v) { p.lissa.scale_margin = number(v); }},
      {"lissa/power_iterations",
       [](auto& p, const auto& v) { p.lissa.power_iterations = integer(v); }},
      {"lissa/power_batch_size",
       [](auto& p, const auto& v) { p.lissa.power_batch_size = integer(v); }},
      {"lissa/hessian", [](auto& p, const auto& v) { p.lissa.hessian = hessianKindFromName(v); }},
      {"lissa/gauss_newton_jvp",
       [](auto& p, const auto& v) { p.lissa.gauss_newton_jvp = gaussNewtonJvpFromName(v); }},
      {"lissa/jvp_relative_step",
       [](auto& p, const auto& v) { p.lissa.jvp_relative_step = number(v); }},
      {"lissa/seed",
       [](auto& p, const auto& v) {
         const long long seed = integer(v);
         if (seed < 0) throw std::invalid_argument("negative");
         p.lissa.seed = static_cast<uint64_t>(seed);
       }},
      {"chunk_size", [](auto& p, const auto& v) { p.chunk_size = count(v); }},
      {"chunks_per_shard", [](auto& p, const auto& v) { p.chunks_per_shard = count(v); }},
      {"elite_fraction", [](auto& p, const auto& v) { p.elite_fraction = number(v); }},
      {"heartbeat_timeout", [](auto& p, const auto& v) { p.heartbeat_timeout = number(v); }},
      {"batch_tasks", [](auto& p, const auto& v) { p.batch_tasks = parseBoolean(v); }},
      {"scoring_method",
       [](auto& p, const auto& v) { p.scoring_method = scoringMethodFromName(v); }},
      {"central_difference_step",
       [](auto& p, const auto& v) { p.central_difference_step = number(v); }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& influenceOptionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& entry : setters()) all.push_back(entry.first);
    all.push_back("tasks");
    return all;
  }();
  return names;
}

void setInfluenceOption(InfluenceJobParams& params, const std::string& name,
                        const std::vector<std::string>& values) {
  if (name == "tasks") {
    params.tasks = values;
    return;
  }
  const auto setter = setters().find(name);
  if (setter == setters().end()) throw std::invalid_argument("unknown option " + name);
  if (values.size() != 1) {
    throw std::invalid_argument("option " + name + " takes one value, got " +
                                std::to_string(values.size()));
  }
  try {
    setter->second(params, values.front());
  } catch (const std::logic_error& error) {
    throw std::invalid_argument("option " + name + ": bad value '" + values.front() + "' (" +
                                error.what() + ")");
  }
}

}  // namespace ftncfm::influence
