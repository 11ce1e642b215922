#include "ftncfm_contrast/contrast_journal.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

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
  return {{"record", e.record},          {"kind", e.kind},
          {"templates", e.templates},    {"description", e.description},
          {"score_i", e.score_i},        {"score_contrast", e.score_contrast},
          {"attempts", attempts},        {"counterexamples", e.counterexamples}};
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

ContrastJournal::ContrastJournal(const std::string& path, const std::string& key) : path_(path) {
  if (path_.empty()) return;
  bool keep = false;
  {
    std::ifstream in(path_);
    std::string line;
    if (in && std::getline(in, line)) {
      try {
        keep = json::parse(line).at("key").get<std::string>() == key;
      } catch (const json::exception&) {
        keep = false;
      }
    }
    while (keep && std::getline(in, line)) {
      try {
        const JournalEntry e = entryFromJson(json::parse(line));
        entries_[e.record] = e;
      } catch (const json::exception&) {
        break;  // a line cut short by a kill: everything before it is whole
      }
    }
  }
  namespace fs = std::filesystem;
  const fs::path p(path_);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  // Rewrite the whole entries (dropping a torn last line), then append from here on.
  out_.open(path_, std::ios::trunc);
  if (!out_) {
    throw std::runtime_error("cannot write the stage-2 journal " + path_ + ": " +
                             std::strerror(errno));
  }
  out_ << json{{"key", key}}.dump() << "\n";
  for (const auto& [record, e] : entries_) out_ << toJson(e).dump() << "\n";
  out_.flush();
}

const JournalEntry* ContrastJournal::find(uint32_t record) const {
  const auto it = entries_.find(record);
  return it == entries_.end() ? nullptr : &it->second;
}

void ContrastJournal::append(const JournalEntry& entry) {
  if (path_.empty()) return;
  out_ << toJson(entry).dump() << "\n";
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write the stage-2 journal " + path_);
}

void ContrastJournal::remove() {
  if (path_.empty()) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace ftncfm::contrast
