// Scene counterexamples for one sample (stage 2): parse -> the key and reference objects in the
// scene (scene_resolution.h) -> templates in order (counterexample_template.h) -> each edit
// validated on the simulator (counterexample_validation.h) -> the first valid ones.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_contrast/counterexample_template.h"
#include "ftncfm_contrast/counterexample_validation.h"
#include "ftncfm_contrast/expected.h"
#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"
#include "ftncfm_sim/scene_spec.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace contrast {

struct Counterexample {
  std::string template_name;
  sim::SceneSpec spec;  // the edited scene at the recorded state (render with placeScene)
  std::string description;
  ValidationResult validation;
};

struct GeneratorParams {
  size_t count = 1;  // how many counterexamples to return at most (one per template)
  int attempts = 3;  // variants (and seeds) tried per template before moving on
  TemplateParams templates;
  ValidationParams validation;
};

// What became of one template for one sample (stage 2's per-template statistics).
struct TemplateAttempt {
  std::string template_name;
  bool applicable = false;  // applicable() said yes
  bool valid = false;       // one of its edits passed validation
  std::string reason;       // why not, when not valid
};

// Tries `templates` (empty: templateOrder(parse)) in order and returns up to `count` valid
// counterexamples, at most one per template; each template gets `attempts` tries (variant k with a
// seed derived from `seed`, its name and k). The error, when none is valid, names the key or
// reference object that does not resolve, or lists every template's reason (not applicable, no
// edit, or invalid). Throws std::invalid_argument for an unknown template name. The environment is
// left in the state of the last validated edit. `attempts`, when given, gets one entry per
// template tried (templates after the count was reached are not tried).
Expected<std::vector<Counterexample>, std::string> generateCounterexamples(
    sim::SimEnv& env, const sim::SceneSpec& scene, const std::vector<double>& joint_positions,
    const std::vector<float>& recorded_action, const InstructionParse& parse,
    const Lexicon& lexicon, const std::vector<std::string>& templates,
    const GeneratorParams& params, uint64_t seed, std::vector<TemplateAttempt>* attempts = nullptr);

}  // namespace contrast
}  // namespace ftncfm
