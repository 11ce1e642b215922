// Stage 2's resume journal: one JSON line per elite as it is done (its counterexamples' templates,
// description, Score_i, Score_c and the templates tried), beside the output. A run killed midway
// (SIGKILL, a crash, a cancel) and started again with the same inputs and counterexample settings
// takes the elites already done from it and computes only the rest, so the refined records are
// the same as an uninterrupted run's, nothing lost or doubled. The refinement settings (beta,
// gamma, normalization) are not part of the key: a beta sweep reuses the counterexamples.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ftncfm_contrast/counterexample_generator.h"
#include "ftncfm_core/line_journal.h"

namespace ftncfm::contrast {

struct JournalEntry {
  uint32_t record = 0;  // index into the stage-1 records
  std::string kind;     // "scene", "language" or "none"
  std::vector<std::string> templates;
  std::string description;
  double score_i = 0.0;
  std::vector<double> score_contrast;
  std::vector<TemplateAttempt> attempts;
  uint32_t counterexamples = 0;
};

class ContrastJournal {
 public:
  // path "" = no journal. A journal at `path` whose key differs (other inputs or settings) is
  // discarded; a last line cut short by a crash is dropped. Throws std::runtime_error naming the
  // file when it cannot be written.
  ContrastJournal(const std::string& path, const std::string& key);

  const JournalEntry* find(uint32_t record) const;
  size_t restored() const { return entries_.size(); }
  // Appends one line and flushes it (so a kill loses at most the elite in progress).
  void append(const JournalEntry& entry);
  // Deletes the file (after the complete output is written).
  void remove();
  const std::string& path() const { return journal_.path(); }

 private:
  std::map<uint32_t, JournalEntry> entries_;
  LineJournal journal_;
};

}  // namespace ftncfm::contrast
