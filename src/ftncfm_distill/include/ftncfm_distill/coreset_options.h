// The named options of a coreset job, shared by the ftncfm_distill command (--synthetic-batch 32)
// and distill_node's parameters (synthetic_batch: 32), so both accept the same settings with one
// meaning (as ftncfm_models/training_options.h does for training). Paths (data set, guide, weights,
// output, checkpoint) are not options: each front end takes them itself. Torch-free.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_distill/coreset_job.h"

namespace ftncfm {
namespace distill {

// Every option name, spelled with '_' (the command line writes --name with '-' for '_').
const std::vector<std::string>& coresetOptionNames();

// Sets option `name` of `spec` from its text; throws std::invalid_argument naming the option for an
// unknown name or a value that is not of the option's kind. Ranges are checked by validate(spec).
void setCoresetOption(CoresetJobSpec& spec, const std::string& name, const std::string& value);

}  // namespace distill
}  // namespace ftncfm
