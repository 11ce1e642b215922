#include "ftncfm_bringup/stage_record.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "ftncfm_core/checksum.h"

namespace ftncfm::bringup {
namespace {

using Json = nlohmann::json;

// "name a -> b" for the first entry of `now` that differs from `before` (or is missing in it).
std::string firstDifference(const std::map<std::string, std::string>& before,
                            const std::map<std::string, std::string>& now) {
  for (const auto& [name, value] : now) {
    const auto found = before.find(name);
    if (found == before.end()) return name + " (new)";
    if (found->second != value) return name + " " + found->second + " -> " + value;
  }
  for (const auto& [name, value] : before) {
    if (!now.count(name)) return name + " (gone)";
  }
  return "";
}

}  // namespace

bool StageKey::operator==(const StageKey& other) const {
  return stage == other.stage && inputs == other.inputs && settings == other.settings;
}

StageRecord recordOutputs(const StageKey& key, const std::vector<std::string>& output_paths) {
  StageRecord record;
  record.key = key;
  for (const std::string& path : output_paths) {
    if (!std::filesystem::is_regular_file(path)) {
      throw std::runtime_error("stage " + key.stage + ": output " + path + " was not written");
    }
    record.outputs[path] = fileChecksum(path);
  }
  return record;
}

void writeStageRecord(const std::string& record_path, const StageRecord& record) {
  Json json = {{"stage", record.key.stage},
               {"inputs", record.key.inputs},
               {"settings", record.key.settings},
               {"outputs", record.outputs}};
  if (record.seconds >= 0) json["seconds"] = record.seconds;
  const std::string tmp = record_path + ".tmp";
  {
    std::ofstream out(tmp);
    out << json.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write the stage record " + tmp);
  }
  std::filesystem::rename(tmp, record_path);
}

std::string whyNotCurrent(const std::string& record_path, const StageKey& key) {
  std::ifstream in(record_path);
  if (!in) return "no record " + record_path;
  StageRecord record;
  try {
    const Json json = Json::parse(in);
    record.key.stage = json.at("stage").get<std::string>();
    record.key.inputs = json.at("inputs").get<std::map<std::string, std::string>>();
    record.key.settings = json.at("settings").get<std::map<std::string, std::string>>();
    record.outputs = json.at("outputs").get<std::map<std::string, std::string>>();
  } catch (const std::exception& err) {
    return "unreadable record " + record_path + ": " + err.what();
  }
  if (record.key.stage != key.stage) return "record of stage " + record.key.stage;
  if (record.key.inputs != key.inputs) {
    return "inputs differ: " + firstDifference(record.key.inputs, key.inputs);
  }
  if (record.key.settings != key.settings) {
    return "settings differ: " + firstDifference(record.key.settings, key.settings);
  }
  for (const auto& [path, checksum] : record.outputs) {
    if (!std::filesystem::is_regular_file(path)) return "output " + path + " is missing";
    if (fileChecksum(path) != checksum) return "output " + path + " changed since it was written";
  }
  return "";
}

double recordedSeconds(const std::string& record_path) {
  std::ifstream in(record_path);
  if (!in) return -1;
  try {
    const Json json = Json::parse(in);
    return json.contains("seconds") ? json.at("seconds").get<double>() : -1;
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace ftncfm::bringup
