// The template classes, one per file (templates/*_template.cpp); makeTemplate names them.
#pragma once

#include <memory>

#include "ftncfm_contrast/counterexample_template.h"

namespace ftncfm {
namespace contrast {

std::unique_ptr<CounterexampleTemplate> makeSubstitutionTemplate();
std::unique_ptr<CounterexampleTemplate> makeScaleTemplate();
std::unique_ptr<CounterexampleTemplate> makePositionTemplate();
std::unique_ptr<CounterexampleTemplate> makeColorTemplate();
std::unique_ptr<CounterexampleTemplate> makeTwinTemplate();

// The key object of the context (throws std::invalid_argument naming the template when the
// scene has no such object).
const sim::ObjectSpec& keyObject(const TemplateContext& context, const std::string& template_name);

}  // namespace contrast
}  // namespace ftncfm
