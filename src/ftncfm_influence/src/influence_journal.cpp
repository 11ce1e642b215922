#include "ftncfm_influence/influence_journal.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "ftncfm_core/checksum.h"

namespace ftncfm::influence {
namespace {

using nlohmann::json;

std::string journalKey(const InfluenceScoringJob& job, int threads) {
  const InfluenceJobParams& p = job.params();
  json tasks = json::array();
  uint64_t s_val_hash = kFnv1a64OffsetBasis;
  for (const TaskSolution& t : job.tasks()) {
    tasks.push_back(t.task);
    s_val_hash = fnv1a64(reinterpret_cast<const uint8_t*>(t.s_val.data()),
                         t.s_val.size() * sizeof(float), s_val_hash);
  }
  // elite_fraction is left out: the elites are chosen from the scores when the results are made.
  const json key = {{"format", "ftncfm_influence_journal"},
                    {"version", 1},
                    {"dataset", job.datasetBlob().checksum},
                    {"model", job.modelBlob().checksum},
                    {"tasks", tasks},
                    {"lissa", json::parse(lissaParamsText(p.lissa))},
                    {"chunk_size", p.chunk_size},
                    {"chunks_per_shard", p.chunks_per_shard},
                    {"batch_tasks", p.batch_tasks},
                    {"scoring_method", scoringMethodName(p.scoring_method)},
                    {"central_difference_step", p.central_difference_step},
                    {"threads", threads},
                    {"s_val", hex64(s_val_hash)}};
  return key.dump();
}

}  // namespace

std::string influenceJournalPath(const std::string& results_path) {
  return results_path + ".journal";
}

InfluenceJournal::InfluenceJournal(const std::string& path, const InfluenceScoringJob& job,
                                   int threads)
    : journal_("stage-1 journal", path, path.empty() ? "" : journalKey(job, threads),
               [this, &job](const std::string& line) {
                 try {
                   const json entry = json::parse(line);
                   const uint32_t shard = entry.at("shard");
                   std::vector<double> scores = entry.at("scores");
                   // The key fixes the shard layout; anything else is not a line this job wrote.
                   if (shard >= job.shards().size() || shards_.count(shard) ||
                       scores.size() != job.shards()[shard].samples.size()) {
                     return false;
                   }
                   for (double s : scores) {
                     if (!std::isfinite(s)) return false;
                   }
                   if (entry.contains("worker")) workers_[shard] = entry.at("worker");
                   shards_[shard] = std::move(scores);
                   return true;
                 } catch (const json::exception&) {
                   return false;
                 }
               }) {}

const std::vector<double>* InfluenceJournal::find(uint32_t shard) const {
  const auto it = shards_.find(shard);
  return it == shards_.end() ? nullptr : &it->second;
}

std::string InfluenceJournal::worker(uint32_t shard) const {
  const auto it = workers_.find(shard);
  return it == workers_.end() ? std::string() : it->second;
}

std::vector<uint32_t> InfluenceJournal::shards() const {
  std::vector<uint32_t> ids;
  for (const auto& entry : shards_) ids.push_back(entry.first);
  return ids;
}

void InfluenceJournal::append(uint32_t shard, const std::vector<double>& scores,
                              const std::string& worker) {
  json entry = {{"shard", shard}, {"scores", scores}};
  if (!worker.empty()) entry["worker"] = worker;
  journal_.append(entry.dump());
}

}  // namespace ftncfm::influence
