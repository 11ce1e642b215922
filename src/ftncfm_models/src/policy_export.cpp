#include "ftncfm_models/policy_export.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "ftncfm_models/model_config_json.h"
#include "ftncfm_models/policy_net.h"

namespace ftncfm::models {
namespace {

void writeBytes(const std::string& path, const void* data, size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out) throw std::runtime_error("exportPolicyForPython: cannot write '" + path + "'");
}

void writeTensor(const std::string& path, const torch::Tensor& t) {
  const auto c = t.detach().contiguous();
  writeBytes(path, c.data_ptr(), c.nbytes());
}

// Every field, so the Python side can rebuild the network or refuse what it does not know;
// strides resolved (cnnStride), so the port needs no copy of the default rule.
nlohmann::json exportedConfigJson(const ModelConfig& c) {
  nlohmann::json j = configJson(c);
  std::vector<int> strides;
  for (size_t i = 0; i < c.cnn_channels.size(); ++i) strides.push_back(c.cnnStride(i));
  j["cnn_strides"] = strides;
  return j;
}

}  // namespace

void exportPolicyForPython(PolicyModel& model, const Dataset& data,
                           const std::vector<size_t>& indices, const std::string& dir) {
  std::filesystem::create_directories(dir);
  PolicyNetImpl& net = model.net();
  net.eval();
  nlohmann::json parameters = nlohmann::json::array();
  std::vector<torch::Tensor> flat;
  for (const auto& item : net.named_parameters()) {
    parameters.push_back({{"name", item.key()}, {"shape", item.value().sizes().vec()}});
    flat.push_back(item.value().detach().flatten());
  }
  writeTensor(dir + "/params.f32", torch::cat(flat));

  const Batch batch = model.encoder().encode(data, indices);
  writeTensor(dir + "/images.f32", batch.images);
  writeTensor(dir + "/tokens.i64", batch.tokens);
  writeTensor(dir + "/padding.u8", batch.padding_mask.to(torch::kUInt8));
  writeTensor(dir + "/state.f32", batch.state);
  writeTensor(dir + "/targets.f32", batch.action);
  {
    torch::NoGradGuard no_grad;
    writeTensor(dir + "/outputs.f32", net.forward(batch));
  }
  const nlohmann::json meta = {{"config", exportedConfigJson(model.config())},
                               {"parameters", parameters},
                               {"parameter_count", model.parameterCount()},
                               {"samples", indices.size()}};
  std::ofstream out(dir + "/model.json");
  out << meta.dump(2) << "\n";
  if (!out)
    throw std::runtime_error("exportPolicyForPython: cannot write '" + dir + "/model.json'");
}

void writeRawFloats(const std::string& path, const std::vector<float>& values) {
  writeBytes(path, values.data(), values.size() * sizeof(float));
}

void writeRawDoubles(const std::string& path, const std::vector<double>& values) {
  writeBytes(path, values.data(), values.size() * sizeof(double));
}

}  // namespace ftncfm::models
