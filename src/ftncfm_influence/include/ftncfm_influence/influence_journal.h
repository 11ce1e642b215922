// Stage 1's resume journal for the ftncfm_influence command and the influence_coordinator: one
// line per scored shard (its id, scores as doubles in shortest round-trip form, and the worker
// that scored it) beside the results file. A run killed while
// scoring and started again with the same inputs and settings solves s_val again (deterministic:
// the same seed, threads and build give the same bits, and the key holds a hash of them), takes
// the journalled shards and scores only the rest, so the results are those of an uninterrupted
// run. The key: the data set's and guide's checksums, every option the scores depend on, the
// thread count and the s_val hash; a journal of another key is replaced (the run starts over).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ftncfm_core/line_journal.h"
#include "ftncfm_influence/influence_job.h"

namespace ftncfm::influence {

// <results path>.journal
std::string influenceJournalPath(const std::string& results_path);

class InfluenceJournal {
 public:
  // path "" = no journal. `job` has solved s_val; `threads` is the torch thread count it scores
  // with. Throws std::runtime_error naming the journal when it cannot be written.
  InfluenceJournal(const std::string& path, const InfluenceScoringJob& job, int threads);

  // The journalled scores of a shard, or null; the worker that scored it ("" if not journalled or
  // written before the field).
  const std::vector<double>* find(uint32_t shard) const;
  std::string worker(uint32_t shard) const;
  // Every journalled shard, in shard order.
  std::vector<uint32_t> shards() const;
  void append(uint32_t shard, const std::vector<double>& scores, const std::string& worker = "");
  // Deletes the file (after the results file is written).
  void remove() { journal_.remove(); }

  const std::string& path() const { return journal_.path(); }
  size_t restored() const { return journal_.restored(); }
  size_t appended() const { return journal_.appended(); }
  bool replacedOther() const { return journal_.replacedOther(); }

 private:
  std::map<uint32_t, std::vector<double>> shards_;
  std::map<uint32_t, std::string> workers_;
  LineJournal journal_;
};

}  // namespace ftncfm::influence
