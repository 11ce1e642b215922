// Word vocabulary of the instruction encoder: lowercase, split on every non-letter, with
// reserved <pad> (id 0) and <unk> (id 1) tokens.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace ftncfm::models {

class Vocabulary {
 public:
  static constexpr int64_t kPad = 0;
  static constexpr int64_t kUnk = 1;

  Vocabulary();  // only <pad> and <unk>
  // Words in first-seen order of the given texts, so the ids are reproducible.
  static Vocabulary build(const std::vector<std::string>& texts);
  // From a saved word list; it must start with <pad>, <unk> and hold no duplicates.
  static Vocabulary fromWords(const std::vector<std::string>& words);

  static std::vector<std::string> words(const std::string& text);  // the split, lowercased
  int64_t id(const std::string& word) const;                       // kUnk when unknown
  // Ids of the text's words, truncated or padded with kPad to max_tokens when max_tokens > 0.
  std::vector<int64_t> encode(const std::string& text, int max_tokens = 0) const;

  const std::vector<std::string>& wordList() const { return words_; }
  size_t size() const { return words_.size(); }

 private:
  void add(const std::string& word);
  std::vector<std::string> words_;
  std::unordered_map<std::string, int64_t> ids_;
};

}  // namespace ftncfm::models
