// The named options of a stage-2 job, shared by the ftncfm_contrast command (--counterexamples-
// per-elite 2) and contrast_node's parameters (counterexamples_per_elite: 2), so both accept the
// same settings with one meaning (as ftncfm_distill/coreset_options.h does for stage 3).
#pragma once

#include <string>
#include <vector>

#include "ftncfm_contrast/contrast_job.h"

namespace ftncfm::contrast {

// Every option name, spelled with '_' (the command line writes --name with '-' for '_').
const std::vector<std::string>& contrastOptionNames();

// Sets option `name` from its text(s) (a list option, `templates`, takes several; a comma-
// separated single text is split); throws std::invalid_argument naming the option for an unknown
// name or a value of the wrong kind. Ranges are checked by ContrastJobParams::validateOptions().
void setContrastOption(ContrastJobParams& params, const std::string& name,
                       const std::vector<std::string>& values);

}  // namespace ftncfm::contrast
