// An influence results row <-> its InfluenceRecord message: what the coordinator publishes and what
// a stage that takes its weights from the topic (distill_node) reads back.
#pragma once

#include <ftncfm_msgs/InfluenceRecord.h>
#include <ftncfm_msgs/InfluenceRecordArray.h>

#include "ftncfm_influence/influence_results.h"

namespace ftncfm::influence {

ftncfm_msgs::InfluenceRecord toRos(const InfluenceRow& row);
// sample_index is not on the message: 0.
InfluenceRow fromRos(const ftncfm_msgs::InfluenceRecord& record);
// The records, data set id and model id of an array; no LiSSA diagnostics or shard log (the
// message does not carry them).
InfluenceResults resultsFromRos(const ftncfm_msgs::InfluenceRecordArray& array);

}  // namespace ftncfm::influence
