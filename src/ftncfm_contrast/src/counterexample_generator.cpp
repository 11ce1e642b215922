#include "ftncfm_contrast/counterexample_generator.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "ftncfm_contrast/scene_resolution.h"
#include "ftncfm_sim/seeded_random.h"

namespace ftncfm {
namespace contrast {

Expected<std::vector<Counterexample>, std::string> generateCounterexamples(
    sim::SimEnv& env, const sim::SceneSpec& scene, const std::vector<double>& joint_positions,
    const std::vector<float>& recorded_action, const InstructionParse& parse,
    const Lexicon& lexicon, const std::vector<std::string>& templates,
    const GeneratorParams& params, uint64_t seed, std::vector<TemplateAttempt>* attempts) {
  if (params.attempts < 1)
    throw std::invalid_argument("generateCounterexamples: attempts must be >= 1");
  const std::vector<std::string> names = templates.empty() ? templateOrder(parse) : templates;
  std::vector<std::unique_ptr<CounterexampleTemplate>> made;
  for (const auto& n : names) made.push_back(makeTemplate(n));  // unknown names throw first

  const auto key = resolveSceneObject(parse.key, scene, lexicon);
  if (!key.ok()) return std::string("key object: " + key.error());
  std::string reference;
  if (parse.reference) {
    const auto ref = resolveSceneObject(*parse.reference, scene, lexicon);
    if (!ref.ok()) return std::string("reference object: " + ref.error());
    reference = ref.value().name;
  }

  std::vector<Counterexample> found;
  std::string reasons;
  // Template errors already start with the template's name.
  const auto note = [&](const std::string& name, const std::string& why) {
    const std::string prefix = name + ": ";
    reasons += (reasons.empty() ? "" : "; ") + (why.rfind(prefix, 0) == 0 ? why : prefix + why);
  };
  for (const auto& t : made) {
    if (found.size() >= params.count) break;
    TemplateContext context{parse,     lexicon,          scene, joint_positions, key.value().name,
                            reference, params.templates, 0};
    const std::string why = t->applicable(context);
    if (!why.empty()) {
      note(t->name(), "not applicable: " + why);
      if (attempts) attempts->push_back({t->name(), false, false, why});
      continue;
    }
    std::set<std::string> tried;  // variants may repeat an edit (a template with one choice)
    std::vector<std::string> failures;
    const auto fail = [&](const std::string& why) {
      if (std::find(failures.begin(), failures.end(), why) == failures.end())
        failures.push_back(why);
    };
    bool valid = false;
    for (int attempt = 0; attempt < params.attempts && !valid; ++attempt) {
      context.seed = sim::SeededRandom(seed, t->name() + "/" + std::to_string(attempt)).next();
      context.variant = attempt;
      TemplateEdit edit;
      try {
        edit = t->apply(context);
      } catch (const std::exception& e) {
        fail(e.what());
        continue;
      }
      if (!tried.insert(edit.spec.hash()).second) continue;
      const ValidationResult v = validateCounterexample(
          env, edit.spec, joint_positions, recorded_action, context, params.validation);
      valid = v.valid;
      if (valid)
        found.push_back({t->name(), edit.spec, edit.description, v});
      else
        fail(edit.description + " is invalid: " + v.reason);
    }
    std::string all;
    for (const auto& f : failures) all += (all.empty() ? "" : " / ") + f;
    if (!valid) note(t->name(), all);
    if (attempts) attempts->push_back({t->name(), true, valid, valid ? "" : all});
  }
  if (found.empty())
    return std::string("no valid counterexample for '" + parse.instruction + "': " + reasons);
  return found;
}

}  // namespace contrast
}  // namespace ftncfm
