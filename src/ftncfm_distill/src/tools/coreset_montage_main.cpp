// ftncfm_coreset_montage: the docs' picture of a coreset (issue 14): per task family, synthetic
// samples next to their nearest real sample and the real sample they started from.
// Usage: kUsage below. Prints a one-line JSON summary to stdout; exit 0 on success, 2 on bad
// arguments (before any work), 1 when the work fails (the message names the file or the id).
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include "ftncfm_core/help_request.h"
#include "ftncfm_core/text_numbers.h"
#include "ftncfm_distill/coreset_montage.h"

namespace {

constexpr char kUsage[] =
    R"(usage: ftncfm_coreset_montage --manifest DIR/coreset/manifest.json --coreset CACHE
                              --dataset CACHE --out PNG [--per-family 4] [--seed 42] [--scale 3]

Draws one block per task family (reach, push, pick/place) of up to --per-family coreset samples,
a seeded choice; per sample three tiles: the synthetic image, its nearest real sample and the
real sample it was initialised from, labelled with the ids and the nearest distance. Prints one
JSON line: per family the samples, the median nearest distance and, over every sample with a
real init, how far synthesis moved it (mean absolute pixel change, high-frequency content of the
synthetic images and of their inits, state and action change per dimension in the data set's
training standard deviations, and how often an action component changed sign).

options:
  --manifest FILE   the coreset's manifest.json (ftncfm_distill)
  --coreset CACHE   the coreset bag ingested by ftncfm_ingest (ids as in the manifest)
  --dataset CACHE   the data set cache the coreset was made from (the manifest's data set id)
  --out PNG         the picture to write (folders created)
  --per-family N    samples shown per family (default 4)
  --seed S          the choice of samples (default 42)
  --scale K         pixel upscaling, nearest neighbour (default 3)
  --help            this text; nothing is done
)";

[[noreturn]] void usageError(const std::string& message) {
  std::cerr << "ftncfm_coreset_montage: " << message << "\n(--help lists the options)\n";
  std::exit(2);
}

ftncfm::distill::CoresetMontageSpec parse(int argc, char** argv) {
  ftncfm::distill::CoresetMontageSpec spec;
  const std::map<std::string, std::string*> paths = {{"--manifest", &spec.manifest_path},
                                                     {"--coreset", &spec.coreset_path},
                                                     {"--dataset", &spec.dataset_path},
                                                     {"--out", &spec.out_path}};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) usageError("unexpected argument '" + arg + "'");
    if (i + 1 >= argc) usageError(arg + " needs a value");
    const std::string value = argv[++i];
    const auto path = paths.find(arg);
    if (path != paths.end()) {
      *path->second = value;
      continue;
    }
    if (arg != "--per-family" && arg != "--scale" && arg != "--seed") {
      usageError("unknown option '" + arg + "'");
    }
    long long number = 0;
    try {
      number = ftncfm::parseInteger(value);
    } catch (const std::invalid_argument&) {
      usageError(arg + ": '" + value + "' is not an integer");
    }
    if (arg == "--seed") {
      if (number < 0) usageError("--seed must not be negative");
      spec.seed = static_cast<uint64_t>(number);
    } else {
      if (number < 1 || number > 64) usageError(arg + " must be in 1..64");
      (arg == "--scale" ? spec.scale : spec.per_family) = static_cast<int>(number);
    }
  }
  for (const auto& [name, value] : paths) {
    if (value->empty()) usageError(name + " is required");
  }
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  if (ftncfm::printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  const ftncfm::distill::CoresetMontageSpec spec = parse(argc, argv);
  try {
    std::cout << ftncfm::distill::makeCoresetMontage(spec).summary_json << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ftncfm_coreset_montage: " << e.what() << std::endl;
    return 1;
  }
}
