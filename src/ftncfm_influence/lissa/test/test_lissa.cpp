// Hessian-vector products, power iteration, LiSSA and its error paths on nets small enough to
// form H exactly.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ftncfm_influence/influence_validation.h"
#include "ftncfm_influence/lissa.h"
#include "ftncfm_influence/reference_solvers.h"
#include "ftncfm_influence/synthetic_problems.h"

namespace fi = ftncfm::influence;

namespace {

fi::SyntheticProblem trainedMlp(uint64_t seed = 0) {
  fi::MlpSpec spec;
  spec.seed = seed;
  auto s = fi::makeMlpProblem(spec);
  fi::AdamSpec adam;
  adam.steps = 300;
  fi::trainAdam(s.problem, s.train, adam);
  return s;
}

fi::SyntheticProblem conv_net() {
  auto s = fi::makeConvMlpProblem({});
  fi::AdamSpec adam;
  adam.steps = 300;
  fi::trainAdam(s.problem, s.train, adam);
  return s;
}

double relativeError(const at::Tensor& a, const at::Tensor& b) {
  return ((a.to(at::kDouble) - b.to(at::kDouble)).norm() / b.to(at::kDouble).norm()).item<double>();
}

}  // namespace

TEST(HessianVector, MatchesExplicitHessianBothKinds) {
  const auto s = trainedMlp();
  const auto v = at::randn({fi::parameterCount(s.problem)});
  auto idx = fi::indexTensor(s.train);
  for (auto kind : {fi::HessianKind::kGaussNewton, fi::HessianKind::kExact}) {
    auto h = fi::explicitHessian(s.problem, s.train, kind);
    EXPECT_LT(relativeError(h, h.t()), 1e-5) << fi::hessianKindName(kind);
    auto hv = fi::hessianVectorProduct(s.problem, idx, v, kind);
    EXPECT_LT(relativeError(hv, h.mv(v.to(at::kDouble))), 1e-4) << fi::hessianKindName(kind);
  }
  // Gauss-Newton is PSD; the exact Hessian of a net is not (its smallest eigenvalue is negative).
  auto gn =
      at::linalg_eigvalsh(fi::explicitHessian(s.problem, s.train, fi::HessianKind::kGaussNewton));
  EXPECT_GT(gn.min().item<double>(), -1e-6 * gn.max().item<double>());
}

TEST(HessianVector, RidgeTermEntersAsL2TimesIdentity) {
  const auto ridge = fi::makeRidgeProblem({});
  const auto v = at::randn({fi::parameterCount(ridge.problem)});
  auto x = ridge.inputs.index_select(0, fi::indexTensor(ridge.train)).to(at::kDouble);
  auto h = (2.0 / static_cast<double>(ridge.train.size())) * x.t().mm(x) +
           ridge.problem.l2 * at::eye(x.size(1), at::kDouble);
  for (auto kind : {fi::HessianKind::kGaussNewton, fi::HessianKind::kExact}) {
    auto hv = fi::hessianVectorProduct(ridge.problem, fi::indexTensor(ridge.train), v, kind);
    EXPECT_LT(relativeError(hv, h.mv(v.to(at::kDouble))), 1e-5);
  }
}

TEST(HessianVector, KeptGraphGivesTheSameBitsAsAFreshOne) {
  // The power iteration and Lanczos reuse one graph on their fixed probe; every product must be
  // the one a fresh graph gives, bit for bit, or the scale (hence the system solved) would move.
  for (const auto& s : {trainedMlp(), conv_net()}) {
    auto idx = fi::indexTensor(s.train);
    for (auto kind : {fi::HessianKind::kGaussNewton, fi::HessianKind::kExact}) {
      const fi::ProductGraph graph(s.problem, idx, kind);
      for (int k = 0; k < 3; ++k) {
        const auto v = at::randn({fi::parameterCount(s.problem)});
        const auto kept = graph.apply(v, {}, /*keep_graph=*/true);
        EXPECT_TRUE(at::equal(kept, fi::hessianVectorProduct(s.problem, idx, v, kind)))
            << fi::hessianKindName(kind) << " product " << k;
      }
    }
  }
}

TEST(PowerIteration, FindsLambdaMaxAndShiftedEnd) {
  const auto s = trainedMlp();
  auto idx = fi::indexTensor(s.train);
  auto gn =
      at::linalg_eigvalsh(fi::explicitHessian(s.problem, s.train, fi::HessianKind::kGaussNewton));
  const double top = gn.max().item<double>();
  auto power = fi::powerIteration(s.problem, idx, fi::HessianKind::kGaussNewton, 200, 1, 0.0, 1e-6);
  EXPECT_NEAR(power.eigenvalue, top, 0.02 * top);
  // GN is singular here (more parameters than outputs): shifted by lambda_max, the dominant
  // eigenvalue is 0 - lambda_max.
  auto shifted =
      fi::powerIteration(s.problem, idx, fi::HessianKind::kGaussNewton, 200, 1, top, 1e-6);
  EXPECT_NEAR(shifted.eigenvalue, -top, 0.02 * top);
}

TEST(Spectrum, LanczosFindsBothEndsOfTheIndefiniteHessian) {
  const auto s = trainedMlp();
  auto ex = at::linalg_eigvalsh(fi::explicitHessian(s.problem, s.train, fi::HessianKind::kExact));
  ASSERT_LT(ex.min().item<double>(), 0.0);  // the trained net's exact Hessian is indefinite
  auto spectrum =
      fi::estimateSpectrum(s.problem, fi::indexTensor(s.train), fi::HessianKind::kExact, 60, 1);
  EXPECT_NEAR(spectrum.lambda_max, ex.max().item<double>(), 1e-3 * ex.max().item<double>());
  EXPECT_LT(spectrum.lambda_min, 0.5 * ex.min().item<double>());  // Ritz values lie inside
  EXPECT_GE(spectrum.lambda_min, ex.min().item<double>() - 1e-6);
}

TEST(Lissa, ConvergesToDampedInverseGaussNewton) {
  EXPECT_GE(fi::lissaExactCosine(trainedMlp(), fi::HessianKind::kGaussNewton, 500), 0.999);
  EXPECT_GE(fi::lissaExactCosine(conv_net(), fi::HessianKind::kGaussNewton, 500), 0.999);
}

TEST(Lissa, ConvergesWithExactIndefiniteHessianByRaisingDamping) {
  const auto s = trainedMlp();
  EXPECT_GE(fi::lissaExactCosine(s, fi::HessianKind::kExact, 500), 0.999);
  fi::LissaParams p;
  p.hessian = fi::HessianKind::kExact;
  const auto r = fi::resolveLissaScale(s.problem, s.train, p);
  ASSERT_LT(r.lambda_min, 0.0);
  EXPECT_GE(r.effective_damping, p.indefinite_margin * -r.lambda_min * (1 - 1e-9));
  EXPECT_DOUBLE_EQ(r.effective_damping, r.damping * r.scale);
  p.raise_damping_for_indefinite = false;
  p.scale = r.scale;
  EXPECT_DOUBLE_EQ(fi::resolveLissaScale(s.problem, s.train, p).damping, 0.01);
}

TEST(Lissa, DefaultsAutoScaleRecordsResidualsAndIsSeeded) {
  const auto s = trainedMlp();
  auto v = fi::meanLossGradient(s.problem, s.validation);
  fi::LissaParams p;  // J = 50, d = 0.01, minibatch 32, R = 1, auto scale
  p.seed = 3;
  auto a = fi::lissaInverseHvp(s.problem, v, s.train, p);
  EXPECT_GT(a.scale, a.lambda_max);
  EXPECT_DOUBLE_EQ(a.scale, p.scale_margin * a.lambda_max);
  EXPECT_DOUBLE_EQ(a.effective_damping, 0.01 * a.scale);
  ASSERT_EQ(a.residuals.size(), 1u);
  ASSERT_EQ(a.residuals[0].size(), 50u);
  EXPECT_LT(a.residuals[0].back(), a.residuals[0].front());
  auto b = fi::lissaInverseHvp(s.problem, v, s.train, p);
  EXPECT_TRUE(at::equal(a.solution, b.solution));
  p.seed = 4;
  auto c = fi::lissaInverseHvp(s.problem, v, s.train, p);
  EXPECT_FALSE(at::equal(a.solution, c.solution));
  p.repeats = 3;
  EXPECT_EQ(fi::lissaInverseHvp(s.problem, v, s.train, p).residuals.size(), 3u);
}

TEST(Lissa, TooSmallScaleGivesDivergenceError) {
  const auto s = trainedMlp();
  auto v = fi::meanLossGradient(s.problem, s.validation);
  fi::LissaParams p;
  const auto lambda_max = fi::resolveLissaScale(s.problem, s.train, p).lambda_max;
  p.scale = 0.2 * lambda_max;
  p.minibatch_size = 1000;
  try {
    fi::lissaInverseHvp(s.problem, v, s.train, p);
    FAIL() << "expected DivergenceError";
  } catch (const fi::DivergenceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("diverged"), std::string::npos) << what;
    EXPECT_NE(what.find("Increase the scale"), std::string::npos) << what;
  }
}

TEST(Lissa, NanInputGivesClearError) {
  auto s = trainedMlp();
  fi::LissaParams p;
  // NaN in a validation target: g_val is NaN.
  auto bad_val = s;
  bad_val.targets = s.targets.clone();
  bad_val.targets[s.validation[0]][0] = std::nan("");
  const auto targets = bad_val.targets;
  bad_val.problem.target = [targets](const at::Tensor& idx) {
    return targets.index_select(0, idx);
  };
  auto v = fi::meanLossGradient(bad_val.problem, bad_val.validation);
  EXPECT_THROW(fi::lissaInverseHvp(bad_val.problem, v, bad_val.train, p), fi::NonFiniteError);
  // NaN in a training input: the Hessian-vector products are NaN.
  auto bad_train = s;
  auto inputs = s.inputs.clone();
  for (auto i : s.train) inputs[i][0] = std::nan("");
  auto params = s.problem.params;
  bad_train.problem.predict = [inputs, params](const at::Tensor& idx) {
    auto x = inputs.index_select(0, idx);
    for (size_t l = 0; l < params.size(); l += 2) {
      x = at::linear(x, params[l], params[l + 1]);
      if (l + 2 < params.size()) x = at::tanh(x);
    }
    return x;
  };
  try {
    fi::lissaInverseHvp(bad_train.problem, fi::meanLossGradient(s.problem, s.validation), s.train,
                        p);
    FAIL() << "expected NonFiniteError";
  } catch (const fi::NonFiniteError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
  // The scale given, no power iteration runs: the recursion's own check must name the step.
  p.scale = 10.0;
  try {
    fi::lissaInverseHvp(bad_train.problem, fi::meanLossGradient(s.problem, s.validation), s.train,
                        p);
    FAIL() << "expected NonFiniteError from the recursion";
  } catch (const fi::NonFiniteError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN/Inf at step 1 of repeat 0"), std::string::npos)
        << e.what();
  }
}

TEST(Lissa, RejectsBadParameters) {
  const auto s = trainedMlp();
  auto v = fi::meanLossGradient(s.problem, s.validation);
  fi::LissaParams p;
  p.depth = 0;
  EXPECT_THROW(fi::lissaInverseHvp(s.problem, v, s.train, p), std::invalid_argument);
  p = {};
  p.damping = 1.5;
  EXPECT_THROW(fi::lissaInverseHvp(s.problem, v, s.train, p), std::invalid_argument);
  p = {};
  EXPECT_THROW(fi::lissaInverseHvp(s.problem, v.narrow(0, 0, 3), s.train, p),
               std::invalid_argument);
  EXPECT_THROW(fi::lissaInverseHvp(s.problem, v, {s.problem.size}, p), std::invalid_argument);
}

TEST(ConjugateGradient, MatchesExplicitSolve) {
  const auto s = trainedMlp();
  auto v = fi::meanLossGradient(s.problem, s.validation);
  const double damping = 0.05;
  auto cg = fi::conjugateGradient(s.problem, s.train, v, fi::HessianKind::kGaussNewton, damping,
                                  500, 1e-6);
  auto h = fi::explicitHessian(s.problem, s.train, fi::HessianKind::kGaussNewton);
  auto exact = at::linalg_solve(h + damping * at::eye(h.size(0), at::kDouble),
                                v.to(at::kDouble).unsqueeze(1))
                   .squeeze(1);
  EXPECT_LT(cg.relative_residual, 1e-4);
  EXPECT_LT(relativeError(cg.solution, exact), 1e-3);
}

TEST(HessianVector, BatchedProductsEqualOneAtATimeBitwise) {
  const auto s = trainedMlp();
  const auto idx = fi::indexTensor({3, 1, 4, 15, 9, 2, 6, 5});
  std::vector<at::Tensor> vs;
  for (int t = 0; t < 3; ++t) vs.push_back(at::randn({fi::parameterCount(s.problem)}));
  for (auto kind : {fi::HessianKind::kGaussNewton, fi::HessianKind::kExact}) {
    const auto batched = fi::hessianVectorProducts(s.problem, idx, vs, kind);
    ASSERT_EQ(batched.size(), vs.size());
    for (size_t t = 0; t < vs.size(); ++t) {
      EXPECT_TRUE(at::equal(batched[t], fi::hessianVectorProduct(s.problem, idx, vs[t], kind)))
          << fi::hessianKindName(kind) << " vector " << t;
    }
  }
}

TEST(HessianVector, ForwardModeJvpEqualsDoubleBackward) {
  const auto s = conv_net();
  const auto idx = fi::indexTensor({0, 5, 7, 11});
  const auto v = at::randn({fi::parameterCount(s.problem)});
  const auto forward = fi::forwardJacobianVectorProduct(s.problem, idx, v);
  const auto outputs = s.problem.predict(idx);
  EXPECT_TRUE(at::equal(forward.outputs, outputs.detach()));
  EXPECT_LT(relativeError(forward.jv, fi::outputJacobianVectorProduct(s.problem, outputs, v)),
            1e-5);
  EXPECT_FALSE(s.problem.params.front()._fw_grad(0).defined());  // the level's tangents are gone
}

TEST(Lissa, AllTasksAtOnceEqualTaskByTaskBitwise) {
  const auto s = trainedMlp();
  // Three "tasks": g_val of three disjoint validation groups.
  std::vector<at::Tensor> vs;
  for (size_t begin = 0; begin < 24; begin += 8) {
    vs.push_back(fi::meanLossGradient(
        s.problem,
        std::vector<int64_t>(s.validation.begin() + begin, s.validation.begin() + begin + 8)));
  }
  fi::LissaParams p;
  p.depth = 30;
  p.repeats = 2;
  p.minibatch_size = 16;
  p.seed = 5;
  const auto together = fi::lissaInverseHvps(s.problem, vs, s.train, p);
  ASSERT_EQ(together.size(), vs.size());
  for (size_t t = 0; t < vs.size(); ++t) {
    const auto alone = fi::lissaInverseHvp(s.problem, vs[t], s.train, p);
    EXPECT_TRUE(at::equal(together[t].solution, alone.solution)) << "task " << t;
    EXPECT_EQ(together[t].scale, alone.scale);
    EXPECT_EQ(together[t].residuals, alone.residuals);
  }
  EXPECT_FALSE(at::equal(together[0].solution, together[1].solution));  // really three tasks
  EXPECT_THROW(fi::lissaInverseHvps(s.problem, {}, s.train, p), std::invalid_argument);
  EXPECT_THROW(fi::lissaInverseHvps(s.problem, {vs[0], vs[1].narrow(0, 0, 3)}, s.train, p),
               std::invalid_argument);
}

// GaussNewtonJvp: J v by differences of plain forward passes instead of forward mode. The
// parameters come back bit for bit, a zero vector gives a zero product, products on one
// minibatch are bitwise the one-at-a-time ones, and the error shrinks as the method's order says.
TEST(HessianVector, DifferenceJvpsApproximateForwardMode) {
  const auto s = conv_net();
  const auto idx = fi::indexTensor({0, 5, 7, 11, 13, 2, 8, 21});
  std::vector<at::Tensor> vs;
  for (int t = 0; t < 3; ++t) vs.push_back(at::randn({fi::parameterCount(s.problem)}));
  vs.push_back(at::zeros({fi::parameterCount(s.problem)}));
  const auto theta = fi::flatParameters(s.problem);
  const auto reference =
      fi::hessianVectorProducts(s.problem, idx, vs, fi::HessianKind::kGaussNewton);
  for (auto jvp :
       {fi::GaussNewtonJvp::kForwardDifference, fi::GaussNewtonJvp::kCentralDifference}) {
    fi::HessianProduct product;
    product.jvp = jvp;
    product.jvp_relative_step = 1e-3;  // this small smooth net's step (the default suits the guide)
    const double tolerance = jvp == fi::GaussNewtonJvp::kCentralDifference ? 1e-3 : 2e-2;
    const auto products = fi::hessianVectorProducts(s.problem, idx, vs, product);
    EXPECT_TRUE(at::equal(fi::flatParameters(s.problem), theta)) << fi::gaussNewtonJvpName(jvp);
    ASSERT_EQ(products.size(), vs.size());
    for (size_t t = 0; t + 1 < vs.size(); ++t) {
      EXPECT_LT(relativeError(products[t], reference[t]), tolerance)
          << fi::gaussNewtonJvpName(jvp) << " vector " << t;
      EXPECT_TRUE(at::equal(products[t], fi::hessianVectorProduct(s.problem, idx, vs[t], product)))
          << fi::gaussNewtonJvpName(jvp) << " vector " << t << ": batched differs from alone";
    }
    EXPECT_EQ(at::count_nonzero(products.back()).item<int64_t>(), 0);
    // Smaller steps, smaller truncation error (down to float rounding, far below these steps).
    product.jvp_relative_step = 1e-2;
    const double coarse =
        relativeError(fi::hessianVectorProduct(s.problem, idx, vs[0], product), reference[0]);
    product.jvp_relative_step = 1e-3;
    const double fine =
        relativeError(fi::hessianVectorProduct(s.problem, idx, vs[0], product), reference[0]);
    EXPECT_LT(fine, coarse) << fi::gaussNewtonJvpName(jvp);
  }
  EXPECT_EQ(fi::gaussNewtonJvpFromName("forward_difference"),
            fi::GaussNewtonJvp::kForwardDifference);
  EXPECT_THROW(fi::gaussNewtonJvpFromName("backward"), std::invalid_argument);
}

TEST(Lissa, DifferenceJvpsGiveTheForwardModeSolution) {
  const auto s = conv_net();
  const auto v = fi::meanLossGradient(s.problem, s.validation);
  fi::LissaParams params;
  params.depth = 30;
  params.minibatch_size = 16;
  params.seed = 7;
  params.jvp_relative_step = 1e-3;  // this small smooth net's step (the default suits the guide)
  const auto reference = fi::lissaInverseHvp(s.problem, v, s.train, params);
  for (auto jvp :
       {fi::GaussNewtonJvp::kForwardDifference, fi::GaussNewtonJvp::kCentralDifference}) {
    params.gauss_newton_jvp = jvp;
    const auto result = fi::lissaInverseHvp(s.problem, v, s.train, params);
    EXPECT_EQ(result.scale, reference.scale) << "the scale estimate is forward mode's";
    EXPECT_LT(relativeError(result.solution, reference.solution), 1e-2)
        << fi::gaussNewtonJvpName(jvp);
  }
  params.jvp_relative_step = 0.0;
  EXPECT_THROW(fi::lissaInverseHvp(s.problem, v, s.train, params), std::invalid_argument);
}
