// ftncfm_record: records a named demonstration data set (cached) or a custom set of expert bags.
//   ftncfm_record --set demo|benchmark --dir DIR
//   ftncfm_record --dir DIR [--tasks a,b] [--episodes N] [--seed S] [--width W] [--height H]
//                 [--compression none|lz4|bz2] [--image-format raw|jpeg|png]
//                 [--action-noise M_PER_S (DART: noise on the executed velocity only)]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "ftncfm_core/help_request.h"
#include "ftncfm_sim/demo_datasets.h"

namespace {

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

constexpr char kUsage[] =
    "usage: ftncfm_record --dir DIR [--set demo|benchmark] [--tasks a,b] [--episodes N]"
    " [--seed S] [--width W] [--height H] [--compression none|lz4|bz2]"
    " [--image-format raw|jpeg|png] [--action-noise M_PER_S]\n";

int usage() {
  std::cerr << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using ftncfm::sim::DemoDatasetSpec;
  std::string dir, set;
  DemoDatasetSpec spec;
  spec.name = "custom";
  if (ftncfm::printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) return usage();
      const std::string value = argv[++i];
      if (arg == "--dir") {
        dir = value;
      } else if (arg == "--set") {
        set = value;
        spec = ftncfm::sim::namedDemoDataset(value);
      } else if (arg == "--tasks") {
        spec.request.tasks = splitCommas(value);
      } else if (arg == "--episodes") {
        spec.request.episodes_per_task = static_cast<uint32_t>(std::stoul(value));
      } else if (arg == "--seed") {
        spec.request.seed = std::stoull(value);
      } else if (arg == "--width") {
        spec.recorder.render.width = std::stoi(value);
      } else if (arg == "--height") {
        spec.recorder.render.height = std::stoi(value);
      } else if (arg == "--compression") {
        spec.recorder.bag.compression = value;
      } else if (arg == "--image-format") {
        spec.recorder.bag.image_format = value;
      } else if (arg == "--action-noise") {
        spec.recorder.action_noise = std::stod(value);
      } else {
        return usage();
      }
    }
    if (dir.empty()) return usage();

    const auto start = std::chrono::steady_clock::now();
    const auto progress = [](const ftncfm::Progress& p) {
      std::printf("\r[record] %llu/%llu episodes, ETA %.0f s   ",
                  static_cast<unsigned long long>(p.done), static_cast<unsigned long long>(p.total),
                  p.eta_seconds < 0 ? 0.0 : p.eta_seconds);
      std::fflush(stdout);
    };
    ftncfm::CancelToken never;
    const bool recorded = ftncfm::sim::ensureDemoDataset(spec, dir, progress, never);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (recorded) {
      std::printf("\n[record] data set '%s' recorded into %s in %.1f s\n", spec.name.c_str(),
                  dir.c_str(), seconds);
    } else {
      std::printf("[record] data set '%s' in %s is up to date (cached)\n", spec.name.c_str(),
                  dir.c_str());
    }
  } catch (const std::exception& err) {
    std::cerr << "\nftncfm_record: " << err.what() << "\n";
    return 1;
  }
  return 0;
}
