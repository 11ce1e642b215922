// The named options of a stage-1 scoring job, shared by the coordinator's parameters
// (lissa/depth: 50) and the ftncfm_influence command (--depth 50), so both accept the same
// settings with one meaning. Paths (data set, guide, output) are not options. Torch-free.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_influence/influence_job.h"

namespace ftncfm::influence {

// Every option name as the coordinator's YAML spells it ("lissa/depth", "chunk_size", ...).
const std::vector<std::string>& influenceOptionNames();

// Sets option `name` from its text(s) (tasks takes a list; the others one value); throws
// std::invalid_argument naming the option on an unknown name or a value of the wrong kind.
// Ranges are checked by InfluenceJobParams::validateOptions().
void setInfluenceOption(InfluenceJobParams& params, const std::string& name,
                        const std::vector<std::string>& values);

}  // namespace ftncfm::influence
