// Touches one exported library of every package, so a missing export, header or install rule
// fails the build or the run.
#include <iostream>

#include "ftncfm_core/checksum.h"
#include "ftncfm_influence/lissa_params.h"
#include "ftncfm_ingest/ingest_params.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_ros/parameter.h"
#include "ftncfm_sim/task_registry.h"

int main() {
  ftncfm::ingest::IngestParams ingest;
  ingest.set("joint_names", {"j0,j1"});
  ftncfm::models::ModelConfig model;
  model.action_dim = 4;
  model.vocabulary_size = 8;
  model.validate();
  const auto tasks = ftncfm::sim::taskNames();
  const std::string hessian =
      ftncfm::influence::hessianKindName(ftncfm::influence::LissaParams().hessian);
  std::cout << "install consumer: fnv1a64(\"a\") = " << ftncfm::hex64(ftncfm::fnv1a64("a")) << ", "
            << tasks.size() << " benchmark tasks, LiSSA Hessian " << hessian
            << ", default image topic " << ingest.image_topic << "\n";
  return tasks.empty() || hessian != "gauss_newton" ? 1 : 0;
}
