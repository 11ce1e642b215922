#include "ftncfm_ingest/task_resolver.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <fstream>
#include <stdexcept>

namespace ftncfm::ingest {

std::string normalizeInstruction(const std::string& text) {
  std::string out;
  bool space = false;
  for (unsigned char c : text) {
    if (std::isspace(c)) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(c));
  }
  while (!out.empty() &&
         (out.back() == '.' || out.back() == '!' || out.back() == '?' || out.back() == ' ')) {
    out.pop_back();
  }
  return out;
}

std::map<std::string, std::string> readStringMapFile(const std::string& path,
                                                     const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(what + " '" + path + "' cannot be opened");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(what + " '" + path + "' is not valid JSON: " + e.what());
  }
  if (!json.is_object()) {
    throw std::runtime_error(what + " '" + path +
                             "' must hold one JSON object {\"key\": \"value\", ...}");
  }
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : json.items()) {
    if (!value.is_string() || value.get<std::string>().empty()) {
      throw std::runtime_error(what + " '" + path + "': the value of '" + key +
                               "' is not a non-empty string");
    }
    out[key] = value.get<std::string>();
  }
  return out;
}

TaskResolver::TaskResolver(const IngestParams& params)
    : source_(params.task_source),
      fixed_task_(params.fixed_task),
      mapping_file_(params.task_mapping_file),
      task_topic_(params.task_topic) {
  if (mapping_file_.empty()) return;
  for (const auto& [instruction, task] : readStringMapFile(mapping_file_, "task mapping file")) {
    mapping_[normalizeInstruction(instruction)] = task;
  }
}

std::optional<std::string> TaskResolver::mapped(const std::string& instruction) const {
  const auto it = mapping_.find(normalizeInstruction(instruction));
  if (it == mapping_.end()) return std::nullopt;
  return it->second;
}

std::string TaskResolver::resolve(const std::string& task_message,
                                  const std::string& instruction) const {
  const auto fromMapping = [&]() {
    if (auto task = mapped(instruction)) return *task;
    throw std::invalid_argument("instruction '" + instruction + "' is not in task mapping file '" +
                                mapping_file_ + "'");
  };
  switch (source_) {
    case TaskSource::kFixed:
      return fixed_task_;
    case TaskSource::kTopic:
      if (task_message.empty()) {
        throw std::invalid_argument("no task message on '" + task_topic_ +
                                    "' (task_source: topic)");
      }
      return task_message;
    case TaskSource::kMapping:
      return fromMapping();
    case TaskSource::kInstruction:
      return normalizeInstruction(instruction);
    case TaskSource::kAuto:
      break;
  }
  if (!task_message.empty()) return task_message;
  if (!mapping_file_.empty()) return fromMapping();
  return normalizeInstruction(instruction);
}

}  // namespace ftncfm::ingest
