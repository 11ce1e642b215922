// The pipeline's final table: one row per policy (full data, coreset, random subset) with its
// closed-loop success rate overall and per task family, how it was trained (samples, steps,
// seconds) and a note (where the checkpoint came from, or why the row is absent). ROS-free.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace ftncfm::bringup {

struct ResultRow {
  std::string policy;                       // "full data", "coreset (ftncfm)", ...
  bool present = true;                      // false: the note says why there is no number
  double success_rate = 0;                  // mean over tasks
  std::map<std::string, double> families;   // family -> mean success over its tasks
  int episodes_per_task = 0;
  size_t train_samples = 0;
  unsigned long long train_steps = 0;
  double train_seconds = 0;
  std::string checkpoint, note;
};

// A Markdown table, then the coreset bag's path on its own line.
std::string resultsTable(const std::vector<ResultRow>& rows, const std::string& coreset_bag);
// The same as JSON (results.json).
std::string resultsJson(const std::vector<ResultRow>& rows, const std::string& coreset_bag);

}  // namespace ftncfm::bringup
