// What makes a pipeline stage's output "complete and current": a record file beside the output
// naming what the stage was run on (its inputs' ids: data set, checkpoint and weights checksums)
// and with what settings, and the checksum of every output file it wrote. A stage whose record
// matches the key it would run with now, and whose outputs still have the recorded checksums, is
// skipped on a rerun. ROS-free.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace ftncfm::bringup {

// What a stage would run on now. Two keys are equal when every entry is.
struct StageKey {
  std::string stage;
  std::map<std::string, std::string> inputs;    // name -> id (a checksum), e.g. dataset -> 3fa1..
  std::map<std::string, std::string> settings;  // name -> value as text, e.g. ratio -> 0.05
  bool operator==(const StageKey& other) const;
};

// The output files of a finished stage and their checksums (FNV-1a 64 of the bytes).
struct StageRecord {
  StageKey key;
  std::map<std::string, std::string> outputs;  // path -> checksum
  // Wall seconds the stage's work took, for the time budget (scripts/pipeline_time.py); not part of
  // what makes a stage current. Negative: not measured (then not written).
  double seconds = -1;
};

// Reads each output's checksum; throws std::runtime_error naming a missing output.
StageRecord recordOutputs(const StageKey& key, const std::vector<std::string>& output_paths);

// Writes the record as JSON (a temporary beside it, then rename), `seconds` when measured; throws
// naming the file.
void writeStageRecord(const std::string& record_path, const StageRecord& record);

// Empty when the stage is current: the record exists, parses, has this key, and every recorded
// output exists with its checksum. Otherwise why not, in words ("no record", "settings differ:
// ratio 0.05 -> 0.1", "output X changed"), for the log.
std::string whyNotCurrent(const std::string& record_path, const StageKey& key);

// The seconds a record holds; negative when it has none or cannot be read.
double recordedSeconds(const std::string& record_path);

}  // namespace ftncfm::bringup
