// influence_validation: checks LiSSA and Score_base against exact references and writes
// docs/results/influence_validation.json. Usage:
//   influence_validation [--out PATH] [--threads N] [--seed S]
#include <ATen/Parallel.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "ftncfm_influence/influence_validation.h"
#include "ftncfm_influence/synthetic_problems.h"

namespace fi = ftncfm::influence;

int main(int argc, char** argv) {
  std::string out = "docs/results/influence_validation.json";
  int threads = 1;
  uint64_t seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "influence_validation: " << arg << " needs a value\n";
      return 2;
    }
    if (arg == "--out") {
      out = argv[++i];
    } else if (arg == "--threads") {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--seed") {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::cerr << "influence_validation: unknown argument " << arg << "\n";
      return 2;
    }
  }
  at::set_num_threads(threads);
  try {
    const auto small = fi::run_small_model_checks(seed);
    std::cout << "small models: lissa_cosine_exact " << small.lissa_cosine_exact
              << ", exact-Hessian option " << small.lissa_cosine_exact_hessian
              << ", score_pearson_exact " << small.score_pearson_exact << ", loo_spearman "
              << small.loo_spearman << std::endl;

    // Stand-in for the guide model until it exists: the largest synthetic net (the bench MLP).
    fi::MlpSpec spec;
    spec.train_samples = 4000;
    spec.validation_samples = 400;
    spec.inputs = 32;
    spec.hidden = {256, 256};
    spec.outputs = 8;
    spec.seed = seed;
    auto model = fi::make_mlp_problem(spec);
    fi::AdamSpec adam;
    adam.steps = 300;
    adam.batch_size = 64;
    adam.learning_rate = 1e-3;
    adam.seed = seed;
    fi::train_adam(model.problem, model.train, adam);
    fi::LissaParams defaults;  // J = 50, d = 0.01, minibatch 32, R = 1, auto scale
    defaults.seed = seed;
    const auto checks = fi::run_model_checks(model.problem, model.train, model.validation,
                                             model.train, defaults, seed + 1);
    std::cout << "model (" << checks.parameters << " params): j50_cosine_cg "
              << checks.j50_cosine_cg << " (CG " << checks.cg_iterations << " iterations, residual "
              << checks.cg_relative_residual << "), seed_spearman " << checks.seed_spearman
              << std::endl;
    auto repeated = defaults;  // how much of the seed spread four repeats remove
    repeated.repeats = 4;
    const auto checks_r4 = fi::run_model_checks(model.problem, model.train, model.validation,
                                                model.train, repeated, seed + 1);
    std::cout << "with R=4: j50_cosine_cg " << checks_r4.j50_cosine_cg << ", seed_spearman "
              << checks_r4.seed_spearman << std::endl;
    const std::string notes =
        "Small-model figures: worst of a 242-parameter tanh MLP and a 578-parameter conv+MLP "
        "(trained 300 Adam steps), Gauss-Newton Hessian; lissa_cosine_exact uses full-batch H, "
        "depth 1500, d=0.01, auto scale; score_pearson_exact uses minibatch 32, depth 1000, R=4; "
        "loo_spearman on ridge regression (80 train / 40 validation, l2=0.05, full batch, depth "
        "400, d=1e-4). j50_cosine_cg and seed_spearman use the default LiSSA (J=50, d=0.01, "
        "minibatch 32, R=1, auto scale) on a stand-in for the guide model, a 32-256-256-8 tanh MLP "
        "(76296 params, 4000 train samples, 300 Adam steps), since the guide model does not exist "
        "yet; CG solves the same damped system (H + d s I) with the full-batch Gauss-Newton H; "
        "seed_spearman compares seeds " +
        std::to_string(seed) + " and " + std::to_string(seed + 1) +
        " over all 4000 training samples; the *_repeats4 keys repeat both with R=4. Threads: " +
        std::to_string(threads) + ".";
    fi::write_validation_json(out, small, checks, notes,
                              {{"j50_cosine_cg_repeats4", checks_r4.j50_cosine_cg},
                               {"seed_spearman_repeats4", checks_r4.seed_spearman}});
    std::cout << "wrote " << out << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "influence_validation: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
