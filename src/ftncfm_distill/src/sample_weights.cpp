#include "ftncfm_distill/sample_weights.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace ftncfm {
namespace distill {

SampleWeights readSampleWeights(const std::string& path, const std::string& field) {
  if (field != "base_score" && field != "refined_weight") {
    throw std::invalid_argument("unknown weight field '" + field +
                                "' (expected base_score or refined_weight)");
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open weights file " + path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const std::exception& error) {
    throw std::runtime_error("weights file " + path + " is not JSON: " + error.what());
  }
  if (!doc.is_object() || doc.value("format", "") != "ftncfm_influence_results") {
    throw std::runtime_error("weights file " + path +
                             " is not an influence results file (format ftncfm_influence_results)");
  }
  if (doc.value("version", 0) != 1) {
    throw std::runtime_error("weights file " + path + " has version " +
                             doc.value("version", nlohmann::json(0)).dump() + ", expected 1");
  }
  SampleWeights weights;
  weights.path = path;
  weights.field = field;
  if (!doc.contains("dataset_id") || !doc.at("dataset_id").is_string() ||
      !doc.contains("records") || !doc.at("records").is_array()) {
    throw std::runtime_error("weights file " + path + " lacks dataset_id or records");
  }
  weights.dataset_id = doc.at("dataset_id").get<std::string>();
  size_t position = 0;
  for (const auto& record : doc.at("records")) {
    const std::string where = "weights file " + path + ", record " + std::to_string(position++);
    if (!record.is_object() || !record.contains("id") || !record.at("id").is_string()) {
      throw std::runtime_error(where + " has no id");
    }
    if (!record.contains(field) || !record.at(field).is_number()) {
      throw std::runtime_error(where + " has no number " + field);
    }
    const std::string id = record.at("id").get<std::string>();
    const double w = record.at(field).get<double>();
    if (!std::isfinite(w)) throw std::runtime_error(where + " (" + id + ") has a non-finite " + field);
    if (!weights.by_id.emplace(id, w).second) {
      throw std::runtime_error(where + " repeats sample id " + id);
    }
  }
  return weights;
}

}  // namespace distill
}  // namespace ftncfm
