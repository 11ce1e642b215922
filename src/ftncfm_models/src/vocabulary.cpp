#include "ftncfm_models/vocabulary.h"

#include <cctype>
#include <stdexcept>

namespace ftncfm::models {

Vocabulary::Vocabulary() {
  add("<pad>");
  add("<unk>");
}

Vocabulary Vocabulary::build(const std::vector<std::string>& texts) {
  Vocabulary vocabulary;
  for (const auto& text : texts) {
    for (const auto& word : words(text)) {
      if (vocabulary.ids_.count(word) == 0) vocabulary.add(word);
    }
  }
  return vocabulary;
}

Vocabulary Vocabulary::fromWords(const std::vector<std::string>& words) {
  if (words.size() < 2 || words[kPad] != "<pad>" || words[kUnk] != "<unk>") {
    throw std::invalid_argument("vocabulary word list must start with <pad>, <unk>");
  }
  Vocabulary vocabulary;
  for (size_t i = 2; i < words.size(); ++i) {
    if (words[i].empty() || vocabulary.ids_.count(words[i]) != 0) {
      throw std::invalid_argument("vocabulary word list has an empty or repeated word '" +
                                  words[i] + "'");
    }
    vocabulary.add(words[i]);
  }
  return vocabulary;
}

std::vector<std::string> Vocabulary::words(const std::string& text) {
  std::vector<std::string> result;
  std::string current;
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::isalpha(byte)) {
      current.push_back(static_cast<char>(std::tolower(byte)));
    } else if (!current.empty()) {
      result.push_back(current);
      current.clear();
    }
  }
  if (!current.empty()) result.push_back(current);
  return result;
}

int64_t Vocabulary::id(const std::string& word) const {
  const auto it = ids_.find(word);
  return it == ids_.end() ? kUnk : it->second;
}

std::vector<int64_t> Vocabulary::encode(const std::string& text, int max_tokens) const {
  std::vector<int64_t> ids;
  for (const auto& word : words(text)) ids.push_back(id(word));
  if (max_tokens > 0) ids.resize(static_cast<size_t>(max_tokens), kPad);
  return ids;
}

void Vocabulary::add(const std::string& word) {
  ids_.emplace(word, static_cast<int64_t>(words_.size()));
  words_.push_back(word);
}

}  // namespace ftncfm::models
