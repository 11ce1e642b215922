// Counterexample templates (stage 2, issue 11 item 2): each edits the rebuilt scene of a sample in
// one named way so that it contradicts the sample's instruction, and changes nothing else. The
// paper's three (substitution, scale, position) and two more (color, twin); an edit is only a
// candidate until counterexample_validation.h has checked it on the simulator.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"
#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace contrast {

struct TemplateParams {
  double scale_up = 2.5;    // "scale": the factor when the enlarged key object fits where it is
  double scale_down = 0.4;  // otherwise this one
  double min_displacement = 0.08;  // m: "position" moves the key at least this far; "twin" keeps
                                   // at least this far from it
  double clearance = 0.02;         // m: free space around a placed or enlarged object's footprint
  int placement_tries = 500;       // random candidate places of "position" and "twin"
};

struct TemplateContext {
  const InstructionParse& parse;
  const Lexicon& lexicon;
  const sim::SceneSpec& scene;                 // the sample's scene, objects at the sample's poses
  const std::vector<double>& joint_positions;  // manipulator joints (SimEnv::jointNames order)
  std::string key_object;                      // scene object names resolved from the parse
  std::string reference_object;                // "" when the parse has no reference
  const TemplateParams& params;
  uint64_t seed = 0;  // every random choice of apply() derives from it
  // Which alternative apply() makes: 0 is the template's first choice (e.g. the factor that fits,
  // the best-fitting shape), 1, 2, ... the next ones, cycling; the generator tries several when
  // the simulator refuses one.
  int variant = 0;
};

struct TemplateEdit {
  sim::SceneSpec spec;      // the edited scene (validated as a spec, not yet on the simulator)
  std::string description;  // what changed, e.g. "moved red_cube from (0.10, 0.02) to ..."
};

class CounterexampleTemplate {
 public:
  virtual ~CounterexampleTemplate() = default;
  virtual std::string name() const = 0;  // "substitution", "scale", "position", "color", "twin"
  // "" when the template can contradict this instruction in this scene, otherwise why not. The
  // default requires the key object to be in the scene.
  virtual std::string applicable(const TemplateContext& context) const;
  // Throws std::invalid_argument (not applicable) or std::runtime_error (no edit found, e.g. no
  // free place), naming the template and the object.
  virtual TemplateEdit apply(const TemplateContext& context) const = 0;
};

// Every template name, the paper's three first.
const std::vector<std::string>& templateNames();
// Throws std::invalid_argument listing the names.
std::unique_ptr<CounterexampleTemplate> makeTemplate(const std::string& name);
// The templates to try for a parse, in order: the paper's three first, position first when the
// instruction has a spatial relation (it contradicts the relation itself), substitution first for
// a relation-free goal such as reach; color only when the instruction names the key's color.
std::vector<std::string> templateOrder(const InstructionParse& parse);

}  // namespace contrast
}  // namespace ftncfm
