// The policy network and a data set as the LiSSA library's RegressionProblem: outputs are the
// policy's normalized actions, targets the samples' normalized actions (so the per-sample loss is
// the training MSE), parameters the policy's parameters (docs/algorithm.md: influence gradients are
// taken w.r.t. the policy's parameters). Pulls in ATen headers: include it only in .cpp files that
// do tensor work.
#pragma once

#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_influence/regression_problem.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::influence {

// Problem indices are indices into data.samples. model and data must outlive the problem; the
// model is put in eval mode (no dropout), so a sample's output does not depend on its batch.
RegressionProblem makePolicyProblem(models::PolicyModel& model, const Dataset& data);

// The same problem over data.samples[rows] encoded once up front: problem index k is rows[k]. The
// same network, loss and numbers as makePolicyProblem without re-encoding each batch (memory: the
// encoded images, 48 KiB per 64x64 sample); influence_bench uses it to time the same work as the
// Python side, which gets encoded inputs.
RegressionProblem makeEncodedPolicyProblem(models::PolicyModel& model, const Dataset& data,
                                           const std::vector<size_t>& rows);

}  // namespace ftncfm::influence
