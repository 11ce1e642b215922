#include "ftncfm_influence/record_conversions.h"

#include "ftncfm_ros/conversions.h"

namespace ftncfm::influence {

ftncfm_msgs::InfluenceRecord toRos(const InfluenceRow& row) {
  ftncfm_msgs::InfluenceRecord rec;
  rec.id = ftncfm_ros::toRos(row.id);
  rec.task = row.task;
  rec.base_score = row.base_score;
  rec.elite = row.elite;
  rec.score_i = row.score_i;
  rec.score_contrast = row.score_contrast;
  rec.delta = row.delta;
  rec.counterexample_template = row.counterexample_template;
  rec.refined_weight = row.refined_weight;
  rec.sampling_probability = row.sampling_probability;
  rec.worker_id = row.worker_id;
  return rec;
}

InfluenceRow fromRos(const ftncfm_msgs::InfluenceRecord& record) {
  InfluenceRow row;
  row.id = ftncfm_ros::fromRos(record.id);
  row.task = record.task;
  row.base_score = record.base_score;
  row.elite = record.elite;
  row.score_i = record.score_i;
  row.score_contrast = record.score_contrast;
  row.delta = record.delta;
  row.counterexample_template = record.counterexample_template;
  row.refined_weight = record.refined_weight;
  row.sampling_probability = record.sampling_probability;
  row.worker_id = record.worker_id;
  return row;
}

InfluenceResults resultsFromRos(const ftncfm_msgs::InfluenceRecordArray& array) {
  InfluenceResults results;
  results.dataset_id = array.dataset_id;
  results.model_id = array.model_id;
  results.records.reserve(array.records.size());
  for (const auto& record : array.records) results.records.push_back(fromRos(record));
  return results;
}

}  // namespace ftncfm::influence
