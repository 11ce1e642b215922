// Touches one exported library of every package, so a missing export, header or install rule
// fails the build or the run.
#include <iostream>

#include "ftncfm_contrast/instruction_parser.h"
#include "ftncfm_contrast/lexicon.h"
#include "ftncfm_core/checksum.h"
#include "ftncfm_distill/task_budgets.h"
#include "ftncfm_influence/lissa_params.h"
#include "ftncfm_ingest/ingest_params.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_ros/parameter.h"
#include "ftncfm_sim/task_registry.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: install_consumer INSTALLED_CONTRAST_DATA_DIR\n";
    return 2;
  }
  ftncfm::ingest::IngestParams ingest;
  ingest.set("joint_names", {"j0,j1"});
  ftncfm::models::ModelConfig model;
  model.action_dim = 4;
  model.vocabulary_size = 8;
  model.validate();
  const auto tasks = ftncfm::sim::taskNames();
  const std::string hessian =
      ftncfm::influence::hessianKindName(ftncfm::influence::LissaParams().hessian);
  // The lexicon from the install space's share folder, not the source tree.
  const ftncfm::contrast::InstructionParser parser(ftncfm::contrast::Lexicon::load(argv[1]));
  const auto parse = parser.parse("put the yellow ball in the bowl");
  const auto budgets = ftncfm::distill::taskBudgets({100, 300}, 0.05);
  if (!parse.ok() || parse.value().relation != "in" || budgets.size() != 2) return 1;
  std::cout << "install consumer: fnv1a64(\"a\") = " << ftncfm::hex64(ftncfm::fnv1a64("a")) << ", "
            << tasks.size() << " benchmark tasks, LiSSA Hessian " << hessian
            << ", default image topic " << ingest.image_topic << ", parse key '"
            << parse.value().key.noun << "', budgets " << budgets[0] << "+" << budgets[1] << "\n";
  return tasks.empty() || hessian != "gauss_newton" ? 1 : 0;
}
