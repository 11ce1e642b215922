#include "ftncfm_bringup/results_table.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <set>
#include <sstream>

namespace ftncfm::bringup {
namespace {

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

}  // namespace

std::string resultsTable(const std::vector<ResultRow>& rows, const std::string& coreset_bag) {
  std::set<std::string> families;
  for (const ResultRow& row : rows) {
    for (const auto& [family, rate] : row.families) families.insert(family);
  }
  std::ostringstream out;
  out << "| policy | success |";
  for (const auto& family : families) out << " " << family << " |";
  out << " episodes/task | train samples | train steps | train time (s) | note |\n|---|---|";
  for (size_t i = 0; i < families.size(); ++i) out << "---|";
  out << "---|---|---|---|---|\n";
  for (const ResultRow& row : rows) {
    out << "| " << row.policy << " | " << (row.present ? fixed(row.success_rate, 2) : "-") << " |";
    for (const auto& family : families) {
      const auto found = row.families.find(family);
      out << " " << (row.present && found != row.families.end() ? fixed(found->second, 2) : "-")
          << " |";
    }
    if (row.present) {
      out << " " << row.episodes_per_task << " | " << row.train_samples << " | "
          << row.train_steps << " | " << fixed(row.train_seconds, 1) << " |";
    } else {
      out << " - | - | - | - |";
    }
    out << " " << row.note << " |\n";
  }
  out << "\ncoreset bag: " << coreset_bag << "\n";
  return out.str();
}

std::string resultsJson(const std::vector<ResultRow>& rows, const std::string& coreset_bag) {
  nlohmann::json json = {{"coreset_bag", coreset_bag}, {"rows", nlohmann::json::array()}};
  for (const ResultRow& row : rows) {
    json["rows"].push_back({{"policy", row.policy},
                            {"present", row.present},
                            {"success_rate", row.success_rate},
                            {"families", row.families},
                            {"episodes_per_task", row.episodes_per_task},
                            {"train_samples", row.train_samples},
                            {"train_steps", row.train_steps},
                            {"train_seconds", row.train_seconds},
                            {"checkpoint", row.checkpoint},
                            {"note", row.note}});
  }
  return json.dump(2) + "\n";
}

}  // namespace ftncfm::bringup
