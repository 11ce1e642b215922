#include "ftncfm_distill/distill_params.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace ftncfm {
namespace distill {
namespace {

template <typename Enum, size_t N>
Enum parseName(const std::string& name, const std::pair<Enum, const char*> (&table)[N],
               const char* what) {
  std::string known;
  for (const auto& [value, text] : table) {
    if (name == text) return value;
    known += (known.empty() ? "" : ", ") + std::string(text);
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + name + "' (known: " + known +
                              ")");
}

template <typename Enum, size_t N>
std::string nameOf(Enum value, const std::pair<Enum, const char*> (&table)[N]) {
  for (const auto& [candidate, text] : table) {
    if (candidate == value) return text;
  }
  throw std::invalid_argument("enum value out of range");
}

const std::pair<RealSide, const char*> kRealSides[] = {{RealSide::kWeighted, "weighted"},
                                                       {RealSide::kSampled, "sampled"}};
const std::pair<PsiNorm, const char*> kPsiNorms[] = {{PsiNorm::kLayerNorm, "layer_norm"},
                                                     {PsiNorm::kBatchNorm, "batch_norm"}};
const std::pair<SyntheticInit, const char*> kInits[] = {{SyntheticInit::kRealByP, "real_by_p"},
                                                        {SyntheticInit::kGaussian, "gaussian"}};
const std::pair<LrSchedule, const char*> kSchedules[] = {{LrSchedule::kConstant, "constant"},
                                                         {LrSchedule::kCosine, "cosine"},
                                                         {LrSchedule::kStep, "step"}};

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("distill parameters: " + message);
}

void validateSchedule(const ScheduleParams& schedule, const std::string& which) {
  require(schedule.min_lr_fraction >= 0.0 && schedule.min_lr_fraction <= 1.0,
          which + ".min_lr_fraction must be in [0, 1]");
  require(schedule.step_size > 0, which + ".step_size must be positive");
  require(schedule.gamma > 0.0 && schedule.gamma <= 1.0, which + ".gamma must be in (0, 1]");
}

nlohmann::json scheduleJson(const ScheduleParams& schedule) {
  return {{"kind", toString(schedule.kind)},
          {"min_lr_fraction", schedule.min_lr_fraction},
          {"step_size", schedule.step_size},
          {"gamma", schedule.gamma}};
}

nlohmann::json toJson(const DistillParams& p) {
  return {
      {"ratio", p.ratio},
      {"seed", p.seed},
      {"independent_tasks", p.independent_tasks},
      {"max_iterations", p.max_iterations},
      {"plateau_window", p.plateau_window},
      {"plateau_patience", p.plateau_patience},
      {"plateau_min_improvement", p.plateau_min_improvement},
      {"synthetic_batch", p.synthetic_batch},
      {"real_side", toString(p.real_side)},
      {"real_batch", p.real_batch},
      {"init", toString(p.init)},
      {"init_noise_std", p.init_noise_std},
      {"loss",
       {{"alpha", p.loss.alpha}, {"beta", p.loss.beta}, {"phase_clamp", p.loss.phase_clamp}}},
      {"psi",
       {{"norm", toString(p.psi.norm)},
        {"frequencies", p.psi.frequencies},
        {"frequency_scale", p.psi.frequency_scale}}},
      {"synthetic_lr", p.synthetic_lr},
      {"standardized_lr", p.standardized_lr},
      {"synthesize",
       {{"images", p.synthesize.images},
        {"states", p.synthesize.states},
        {"actions", p.synthesize.actions}}},
      {"synthetic_beta1", p.synthetic_beta1},
      {"synthetic_beta2", p.synthetic_beta2},
      {"synthetic_weight_decay", p.synthetic_weight_decay},
      {"synthetic_schedule", scheduleJson(p.synthetic_schedule)},
      {"psi_lr", p.psi_lr},
      {"psi_momentum", p.psi_momentum},
      {"psi_weight_decay", p.psi_weight_decay},
      {"psi_schedule", scheduleJson(p.psi_schedule)},
      {"feature_chunk", p.feature_chunk},
      {"checkpoint_path", p.checkpoint_path},
      {"checkpoint_every", p.checkpoint_every},
      {"resume", p.resume},
      {"device", p.device},
  };
}

}  // namespace

std::string toString(RealSide value) { return nameOf(value, kRealSides); }
std::string toString(PsiNorm value) { return nameOf(value, kPsiNorms); }
std::string toString(SyntheticInit value) { return nameOf(value, kInits); }
std::string toString(LrSchedule value) { return nameOf(value, kSchedules); }
RealSide parseRealSide(const std::string& name) { return parseName(name, kRealSides, "real side"); }
PsiNorm parsePsiNorm(const std::string& name) { return parseName(name, kPsiNorms, "psi norm"); }
SyntheticInit parseSyntheticInit(const std::string& name) {
  return parseName(name, kInits, "synthetic init");
}
LrSchedule parseLrSchedule(const std::string& name) {
  return parseName(name, kSchedules, "learning-rate schedule");
}

void validate(const DistillParams& p) {
  require(p.ratio > 0.0 && p.ratio <= 1.0,
          "ratio must be in (0, 1], got " + std::to_string(p.ratio));
  require(p.max_iterations > 0, "max_iterations must be positive");
  require(p.plateau_window >= 0, "plateau_window must be >= 0 (0 disables the plateau rule)");
  require(p.plateau_patience > 0, "plateau_patience must be positive");
  require(p.plateau_min_improvement >= 0.0, "plateau_min_improvement must be >= 0");
  require(p.synthetic_batch > 0, "synthetic_batch must be positive");
  require(p.synthesize.images || p.synthesize.states || p.synthesize.actions,
          "synthesize: at least one of images, states and actions must be synthesized");
  require(p.real_batch > 0, "real_batch must be positive");
  require(p.init_noise_std >= 0.0, "init_noise_std must be >= 0");
  require(p.loss.alpha >= 0.0 && p.loss.beta >= 0.0 && p.loss.alpha + p.loss.beta > 0.0,
          "loss.alpha and loss.beta must be >= 0 and not both 0");
  require(p.loss.phase_clamp > 0.0,
          "loss.phase_clamp must be positive (sqrt has no gradient at 0)");
  require(p.psi.frequencies > 0, "psi.frequencies must be positive");
  require(p.psi.frequency_scale > 0.0, "psi.frequency_scale must be positive");
  require(p.synthetic_lr > 0.0 && std::isfinite(p.synthetic_lr), "synthetic_lr must be positive");
  require(p.synthetic_beta1 >= 0.0 && p.synthetic_beta1 < 1.0, "synthetic_beta1 must be in [0, 1)");
  require(p.synthetic_beta2 >= 0.0 && p.synthetic_beta2 < 1.0, "synthetic_beta2 must be in [0, 1)");
  require(p.synthetic_weight_decay >= 0.0, "synthetic_weight_decay must be >= 0");
  require(p.psi_lr > 0.0 && std::isfinite(p.psi_lr), "psi_lr must be positive");
  require(p.psi_momentum >= 0.0 && p.psi_momentum < 1.0, "psi_momentum must be in [0, 1)");
  require(p.psi_weight_decay >= 0.0, "psi_weight_decay must be >= 0");
  validateSchedule(p.synthetic_schedule, "synthetic_schedule");
  validateSchedule(p.psi_schedule, "psi_schedule");
  require(p.feature_chunk > 0, "feature_chunk must be positive");
  require(p.checkpoint_every > 0, "checkpoint_every must be positive");
}

std::string paramsJson(const DistillParams& params) { return toJson(params).dump(); }

namespace {

ScheduleParams scheduleFromJson(const nlohmann::json& json) {
  ScheduleParams s;
  s.kind = parseLrSchedule(json.at("kind").get<std::string>());
  s.min_lr_fraction = json.at("min_lr_fraction").get<double>();
  s.step_size = json.at("step_size").get<int64_t>();
  s.gamma = json.at("gamma").get<double>();
  return s;
}

}  // namespace

DistillParams paramsFromJson(const std::string& text) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    DistillParams p;
    p.ratio = j.at("ratio").get<double>();
    p.seed = j.at("seed").get<uint64_t>();
    p.independent_tasks = j.at("independent_tasks").get<bool>();
    p.max_iterations = j.at("max_iterations").get<int64_t>();
    p.plateau_window = j.at("plateau_window").get<int64_t>();
    p.plateau_patience = j.at("plateau_patience").get<int64_t>();
    p.plateau_min_improvement = j.at("plateau_min_improvement").get<double>();
    p.synthetic_batch = j.at("synthetic_batch").get<int64_t>();
    p.real_side = parseRealSide(j.at("real_side").get<std::string>());
    p.real_batch = j.at("real_batch").get<int64_t>();
    p.init = parseSyntheticInit(j.at("init").get<std::string>());
    p.init_noise_std = j.at("init_noise_std").get<double>();
    const nlohmann::json& loss = j.at("loss");
    p.loss.alpha = loss.at("alpha").get<double>();
    p.loss.beta = loss.at("beta").get<double>();
    p.loss.phase_clamp = loss.at("phase_clamp").get<double>();
    const nlohmann::json& psi = j.at("psi");
    p.psi.norm = parsePsiNorm(psi.at("norm").get<std::string>());
    p.psi.frequencies = psi.at("frequencies").get<int64_t>();
    p.psi.frequency_scale = psi.at("frequency_scale").get<double>();
    p.synthetic_lr = j.at("synthetic_lr").get<double>();
    p.standardized_lr = j.at("standardized_lr").get<bool>();
    const nlohmann::json& synthesize = j.at("synthesize");
    p.synthesize.images = synthesize.at("images").get<bool>();
    p.synthesize.states = synthesize.at("states").get<bool>();
    p.synthesize.actions = synthesize.at("actions").get<bool>();
    p.synthetic_beta1 = j.at("synthetic_beta1").get<double>();
    p.synthetic_beta2 = j.at("synthetic_beta2").get<double>();
    p.synthetic_weight_decay = j.at("synthetic_weight_decay").get<double>();
    p.synthetic_schedule = scheduleFromJson(j.at("synthetic_schedule"));
    p.psi_lr = j.at("psi_lr").get<double>();
    p.psi_momentum = j.at("psi_momentum").get<double>();
    p.psi_weight_decay = j.at("psi_weight_decay").get<double>();
    p.psi_schedule = scheduleFromJson(j.at("psi_schedule"));
    p.feature_chunk = j.at("feature_chunk").get<int64_t>();
    p.checkpoint_path = j.at("checkpoint_path").get<std::string>();
    p.checkpoint_every = j.at("checkpoint_every").get<int64_t>();
    p.resume = j.at("resume").get<bool>();
    p.device = j.at("device").get<std::string>();
    return p;
  } catch (const nlohmann::json::exception& error) {
    throw std::invalid_argument(std::string("distill parameters JSON: ") + error.what());
  }
}

std::string trajectoryJson(const DistillParams& params) {
  nlohmann::json json = toJson(params);
  for (const char* key : {"checkpoint_path", "checkpoint_every", "resume", "device"}) {
    json.erase(key);
  }
  return json.dump();
}

}  // namespace distill
}  // namespace ftncfm
