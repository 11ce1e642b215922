#include "ftncfm_influence/policy_problem.h"

#include <ATen/ATen.h>

#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "ftncfm_models/policy_net.h"

namespace ftncfm::influence {

using models::Batch;
using models::BatchEncoder;
using models::Normalizer;
using models::PolicyModel;
using models::PolicyNetImpl;
namespace {

std::vector<size_t> toSampleIndices(const at::Tensor& idx, size_t n) {
  const auto flat = idx.to(at::kLong).contiguous();
  const int64_t* data = flat.data_ptr<int64_t>();
  std::vector<size_t> out(static_cast<size_t>(flat.numel()));
  for (size_t i = 0; i < out.size(); ++i) {
    if (data[i] < 0 || static_cast<size_t>(data[i]) >= n) {
      throw std::out_of_range("policy problem: sample index " + std::to_string(data[i]) +
                              " outside the data set of " + std::to_string(n) + " samples");
    }
    out[i] = static_cast<size_t>(data[i]);
  }
  return out;
}

}  // namespace

influence::RegressionProblem makePolicyProblem(PolicyModel& model, const Dataset& data) {
  PolicyNetImpl& net = model.net();
  net.eval();
  const BatchEncoder& encoder = model.encoder();
  const size_t action_dim = static_cast<size_t>(encoder.config().action_dim);

  // Normalized actions of every sample, once: targets are then an index_select, and the encoder
  // (image decoding) runs only in predict. Same Normalizer::normalize as BatchEncoder::encode.
  auto targets = at::empty(
      {static_cast<int64_t>(data.samples.size()), static_cast<int64_t>(action_dim)}, at::kFloat);
  float* target_data = targets.data_ptr<float>();
  for (size_t i = 0; i < data.samples.size(); ++i) {
    const Sample& sample = data.samples[i];
    if (sample.action.size() != action_dim) {
      throw std::invalid_argument("sample " + sample.id.str() + " has an action of " +
                                  std::to_string(sample.action.size()) +
                                  " entries, the model expects " + std::to_string(action_dim));
    }
    const auto normalized = encoder.actionNormalizer().normalize(sample.action);
    std::memcpy(target_data + i * action_dim, normalized.data(), action_dim * sizeof(float));
  }

  influence::RegressionProblem problem;
  for (const auto& p : net.parameters()) problem.params.push_back(p);
  problem.size = static_cast<int64_t>(data.samples.size());
  problem.l2 = 0.0;  // AdamW's decoupled weight decay is not part of the loss
  // The last batch encoded, reused while the same samples are asked for: a LiSSA step predicts
  // its minibatch once per vector (difference or forward-mode J v) and once for its graph, so the
  // encoding (pixels to floats, instruction tokens, state normalization) ran up to ten times a
  // step. The net never writes to its inputs, so the reused tensors are the ones encode gives.
  struct LastBatch {
    std::mutex mutex;
    std::vector<size_t> rows;
    Batch batch;
  };
  auto last = std::make_shared<LastBatch>();
  problem.predict = [&net, &encoder, &data, last](const at::Tensor& idx) {
    std::vector<size_t> rows = toSampleIndices(idx, data.samples.size());
    Batch batch;
    {
      std::lock_guard<std::mutex> lock(last->mutex);
      if (!last->batch.images.defined() || rows != last->rows) {
        last->batch = encoder.encode(data, rows);
        last->rows = std::move(rows);
      }
      batch = last->batch;
    }
    return net.forward(batch);
  };
  problem.target = [targets, n = data.samples.size()](const at::Tensor& idx) {
    toSampleIndices(idx, n);  // range check with the same message as predict
    return targets.index_select(0, idx.to(at::kLong));
  };
  return problem;
}

influence::RegressionProblem makeEncodedPolicyProblem(PolicyModel& model, const Dataset& data,
                                                      const std::vector<size_t>& rows) {
  PolicyNetImpl& net = model.net();
  net.eval();
  const Batch encoded = model.encoder().encode(data, rows);
  const auto n = static_cast<int64_t>(rows.size());
  auto checked = [n](const at::Tensor& idx) {
    const auto rows_idx = idx.to(at::kLong);
    if (rows_idx.numel() > 0 &&
        (rows_idx.min().item<int64_t>() < 0 || rows_idx.max().item<int64_t>() >= n)) {
      throw std::out_of_range("encoded policy problem: index outside the " + std::to_string(n) +
                              " encoded samples");
    }
    return rows_idx;
  };
  influence::RegressionProblem problem;
  for (const auto& p : net.parameters()) problem.params.push_back(p);
  problem.size = n;
  problem.l2 = 0.0;
  problem.predict = [&net, encoded, checked](const at::Tensor& idx) {
    return net.forward(encoded.index(checked(idx)));
  };
  problem.target = [encoded, checked](const at::Tensor& idx) {
    return encoded.action.index_select(0, checked(idx));
  };
  return problem;
}

}  // namespace ftncfm::influence
