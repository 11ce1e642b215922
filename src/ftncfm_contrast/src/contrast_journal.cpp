#include "ftncfm_contrast/contrast_journal.h"

#include <nlohmann/json.hpp>

namespace ftncfm::contrast {
namespace {

using nlohmann::json;

json toJson(const JournalEntry& e) {
  json attempts = json::array();
  for (const auto& a : e.attempts) {
    attempts.push_back({{"template", a.template_name},
                        {"applicable", a.applicable},
                        {"valid", a.valid},
                        {"reason", a.reason}});
  }
  return {{"record", e.record},       {"kind", e.kind},
          {"templates", e.templates}, {"description", e.description},
          {"score_i", e.score_i},     {"score_contrast", e.score_contrast},
          {"attempts", attempts},     {"counterexamples", e.counterexamples}};
}

JournalEntry entryFromJson(const json& j) {
  JournalEntry e;
  e.record = j.at("record");
  e.kind = j.at("kind");
  e.templates = j.at("templates").get<std::vector<std::string>>();
  e.description = j.at("description");
  e.score_i = j.at("score_i");
  e.score_contrast = j.at("score_contrast").get<std::vector<double>>();
  for (const auto& a : j.at("attempts")) {
    e.attempts.push_back({a.at("template"), a.at("applicable"), a.at("valid"), a.at("reason")});
  }
  e.counterexamples = j.at("counterexamples");
  return e;
}

}  // namespace

ContrastJournal::ContrastJournal(const std::string& path, const std::string& key)
    : journal_("stage-2 journal", path, json{{"key", key}}.dump(), [this](const std::string& line) {
        try {
          const JournalEntry e = entryFromJson(json::parse(line));
          entries_[e.record] = e;
          return true;
        } catch (const json::exception&) {
          return false;  // everything before it is whole
        }
      }) {}

const JournalEntry* ContrastJournal::find(uint32_t record) const {
  const auto it = entries_.find(record);
  return it == entries_.end() ? nullptr : &it->second;
}

void ContrastJournal::append(const JournalEntry& entry) { journal_.append(toJson(entry).dump()); }

void ContrastJournal::remove() { journal_.remove(); }

}  // namespace ftncfm::contrast
