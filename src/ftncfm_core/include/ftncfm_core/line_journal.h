// A long job's resume journal (issue 15): a text file beside the job's output whose first line is
// a key naming everything the work depends on (the inputs' checksums, the settings), then one line
// per finished unit of work, each handed to the kernel as it is done. A job killed midway (SIGKILL,
// a crash, a cancel) and started again with the same key keeps the units already done and
// computes only the rest; a journal of another key is replaced, and a last line cut short by the
// kill is dropped. The lines' format is the caller's (stage 2's elites, stage 1's shards).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace ftncfm {

class LineJournal {
 public:
  // Takes one whole line of a journal with this key; false rejects it and every line after it
  // (a line that does not parse: they are written again by the job).
  using LineReader = std::function<bool(const std::string& line)>;

  // path "" = no journal (append and remove do nothing). Reads a journal at `path` whose first
  // line is `key`, hands its whole lines to `restore`, then rewrites the file with the key and the
  // lines taken, so appends follow the last whole line. `what` names the journal in errors:
  // std::runtime_error "cannot write the <what> '<path>': <reason>". `key` holds no newline.
  LineJournal(const std::string& what, const std::string& path, const std::string& key,
              const LineReader& restore);
  ~LineJournal();
  LineJournal(const LineJournal&) = delete;
  LineJournal& operator=(const LineJournal&) = delete;

  const std::string& path() const { return path_; }
  // Lines taken from the file at start.
  size_t restored() const { return restored_; }
  // A journal of another key (other inputs or settings) was at path and has been replaced.
  bool replacedOther() const { return replaced_other_; }
  // Lines appended by this process.
  size_t appended() const { return appended_; }

  // Writes line + '\n' (line holds no newline). Throws std::runtime_error as above.
  void append(const std::string& line);
  // Closes and deletes the file (once the job's complete output is written).
  void remove();

 private:
  void writeAll(const std::string& text);

  std::string what_;
  std::string path_;
  int fd_ = -1;
  size_t restored_ = 0;
  size_t appended_ = 0;
  bool replaced_other_ = false;
};

}  // namespace ftncfm
