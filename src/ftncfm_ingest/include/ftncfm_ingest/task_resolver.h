// Which task an episode belongs to (docs/algorithm.md, Data): an explicit task topic, a mapping
// file, or the normalized instruction text, as IngestParams::task_source says.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "ftncfm_ingest/ingest_params.h"

namespace ftncfm::ingest {

// A JSON file of one object of non-empty strings {"key": "value", ...} (a task or instruction
// mapping file); throws std::runtime_error naming `what` and the file.
std::map<std::string, std::string> readStringMapFile(const std::string& path,
                                                     const std::string& what);

// Lower case, trimmed, inner whitespace collapsed to one space, trailing . ! ? removed.
std::string normalizeInstruction(const std::string& text);

class TaskResolver {
 public:
  // Loads the mapping file when one is given; throws std::runtime_error naming the file.
  explicit TaskResolver(const IngestParams& params);
  // The task of an episode; `task_message` is empty when the episode had none. Throws
  // std::invalid_argument saying why no task can be given.
  std::string resolve(const std::string& task_message, const std::string& instruction) const;

 private:
  std::optional<std::string> mapped(const std::string& instruction) const;

  TaskSource source_;
  std::string fixed_task_, mapping_file_, task_topic_;
  std::map<std::string, std::string> mapping_;  // normalized instruction -> task
};

}  // namespace ftncfm::ingest
