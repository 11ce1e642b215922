// Every parameter of stage 3 (docs/algorithm.md, "Stage 3: influence-weighted NCFM"), with its
// default. Torch-free, so nodes and tools can read and print parameters without compiling LibTorch
// headers.
#pragma once

#include <cstdint>
#include <string>

namespace ftncfm {
namespace distill {

// How the real side's characteristic function is formed (both agree in expectation).
enum class RealSide {
  kWeighted,  // sum_i p_i exp(i t^T h_i) over all of the task's training samples (p renormalized
              // per task)
  kSampled,   // a minibatch of real_batch samples drawn by p with replacement, then a plain mean
};

// The normalization after each of psi's Linear layers.
enum class PsiNorm {
  kLayerNorm,  // the paper's SampleNet
  kBatchNorm,  // the NCFM code's option (statistics over the batch of noise vectors)
};

// How the learnable synthetic tensors start.
enum class SyntheticInit {
  kRealByP,   // copies of real samples drawn by p without replacement (the docs/algorithm.md
              // default)
  kGaussian,  // images N(0.5, init_noise_std) clamped to [0, 1]; states and actions N(mean, std) of
              // the task's real samples (per dimension)
};

// Learning-rate schedule; the rate is a pure function of the iteration (resumes need no state).
enum class LrSchedule {
  kConstant,
  kCosine,  // lr * (f + (1 - f) * (1 + cos(pi * i / max_iterations)) / 2), f = min_lr_fraction
  kStep,    // lr * gamma^(floor(i / step_size))
};

struct ScheduleParams {
  LrSchedule kind = LrSchedule::kCosine;
  double min_lr_fraction = 0.1;  // kCosine: the rate at the cap as a fraction of lr
  int64_t step_size = 500;       // kStep: iterations between decays
  double gamma = 0.5;            // kStep: decay factor
};

// The characteristic-function loss (NCFM reference): mean_k sqrt(alpha amp_k + beta pha_k).
struct CfLossParams {
  double alpha = 0.5;  // weight of the amplitude term
  double beta = 0.5;   // weight of the phase term (docs/algorithm.md's beta_p)
  double phase_clamp =
      1e-12;  // pha is clamped below at this (float round-off makes it slightly < 0)
};

// The sampling network psi: noise [K, D] -> frequencies t [K, D].
struct PsiParams {
  PsiNorm norm = PsiNorm::kLayerNorm;
  int64_t frequencies = 1024;    // K, the number of frequencies per iteration (NCFM: 1024 to 4096)
  double frequency_scale = 1.0;  // t = scale * psi(noise); Tanh bounds each component to [-1, 1]
};

// Which parts of a synthetic sample the descent changes. A part left out keeps its init's values
// (kRealByP: its real row's, e.g. the expert's action labels when actions is false; kGaussian:
// its draw), so the synthesis can be confined to what the policy sees and leave what it learns
// to output as recorded (docs/distill.md, "What the synthesis changes").
struct SynthesizedParts {
  bool images = true;
  bool states = true;
  bool actions = true;
};

struct DistillParams {
  // Budget: |D_synth| / |D_real| in samples, split over tasks in proportion (taskBudgets()).
  double ratio = 0.05;
  uint64_t seed = 42;  // every random choice (init, psi init, noise, minibatches) derives from it

  // false: one psi serves every task (its ascent step sums the tasks' frequency gradients), one
  // plateau rule for the run. true: each task is distilled on its own (taskParams: its own psi,
  // seed, plateau rule and checkpoint), so tasks can go to distill workers on other machines and
  // the result does not depend on where each task ran.
  bool independent_tasks = false;

  // Stopping: the iteration cap, and a plateau rule over window means of the loss.
  int64_t max_iterations = 1000;
  int64_t plateau_window = 100;           // iterations per window; 0 disables the plateau rule
  int64_t plateau_patience = 3;           // stop after this many windows without improvement
  double plateau_min_improvement = 0.01;  // relative improvement of a window mean over the best

  // Per-iteration work: a synthetic minibatch per task (cost independent of the ratio) and the
  // real side.
  int64_t synthetic_batch = 32;  // per task; all of a task's synthetic samples when it has fewer
  // kSampled by default: on the benchmark set the weighted side over all N costs 0.64 s of the
  // loop's 0.78 s per iteration (docs/distill.md, "Choosing the defaults"), which a 10-minute
  // budget cannot hold; both agree in expectation.
  RealSide real_side = RealSide::kSampled;
  int64_t real_batch = 256;  // per task, kSampled only

  SyntheticInit init = SyntheticInit::kRealByP;
  double init_noise_std = 0.2;  // kGaussian: std of the image noise around 0.5

  CfLossParams loss;
  PsiParams psi;

  // Descent on the synthetic tensors: AdamW. Weight decay defaults to 0 because decoupled decay
  // pulls pixels towards black and states towards 0; it is there for completeness.
  double synthetic_lr = 0.001;
  // true: a synthetic state or action dimension steps lr x (that dimension's standard deviation
  // over the task's real training samples), i.e. lr in standardized units; pixels keep lr in
  // [0, 1] units. false: every tensor in its raw units (one lr for a joint angle in radians and a
  // finger opening of a few millimetres, which let low-spread dimensions drift several standard
  // deviations outside the data: docs/distill.md, "Choosing the defaults").
  bool standardized_lr = true;
  SynthesizedParts synthesize;
  double synthetic_beta1 = 0.9;
  double synthetic_beta2 = 0.999;
  double synthetic_weight_decay = 0.0;
  ScheduleParams synthetic_schedule;

  // Ascent on psi: SGD with momentum (the NCFM reference).
  double psi_lr = 0.01;
  double psi_momentum = 0.9;
  double psi_weight_decay = 0.0;
  ScheduleParams psi_schedule;

  // Real features are computed once (the feature network is frozen) in chunks of this size.
  int64_t feature_chunk = 256;

  // Checkpoints: written atomically every checkpoint_every iterations, at the end and on cancel;
  // an empty path disables them. A run whose checkpoint exists resumes from it (resume = true).
  std::string checkpoint_path;
  int64_t checkpoint_every = 100;
  bool resume = true;

  // Where every tensor lives ("cpu", "cuda", "cuda:1"); random draws are made on the CPU and moved,
  // so a run is the same sequence of choices on any device.
  std::string device = "cpu";
};

// Names of the enums as written in JSON and on command lines; parse*() throw on an unknown name.
std::string toString(RealSide value);
std::string toString(PsiNorm value);
std::string toString(SyntheticInit value);
std::string toString(LrSchedule value);
RealSide parseRealSide(const std::string& name);
PsiNorm parsePsiNorm(const std::string& name);
SyntheticInit parseSyntheticInit(const std::string& name);
LrSchedule parseLrSchedule(const std::string& name);

// Throws std::invalid_argument with the reason when a value is out of range (ratio outside (0, 1],
// non-positive sizes, negative rates, ...).
void validate(const DistillParams& params);

// Every parameter as a JSON object text (for manifests and checkpoints).
std::string paramsJson(const DistillParams& params);
// The parameters a checkpoint's trajectory depends on (all but the checkpoint path and period,
// resume and the device), as JSON text: a resume refuses a checkpoint whose text differs.
std::string trajectoryJson(const DistillParams& params);
// The inverse of paramsJson (a distill worker receives its task's parameters so); throws
// std::invalid_argument naming a missing or mistyped key or an unknown enum name.
DistillParams paramsFromJson(const std::string& text);

}  // namespace distill
}  // namespace ftncfm
