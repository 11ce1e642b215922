// ftncfm_ingest: the ingest library for scripts, without a ROS master.
//   ftncfm_ingest -o data/dataset.ftds [--NAME VALUE]... BAG_OR_FOLDER...
// A folder stands for every *.bag in it, in name order (as for ingest_node's bag_paths).
// NAME is any parameter of config/ingest.yaml; lists are comma-separated. Exit 0 on success, 2 on
// a wrong command line or an output that cannot be written (before any bag is read), 1 when the
// ingest or the write fails. A killed run writes nothing (the cache is renamed into place whole):
// run it again.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_ingest/bag_paths.h"
#include "ftncfm_ingest/ingest.h"

namespace {

// On stdout when asked for (--help), on stderr after a wrong command line.
void usage(std::ostream& out = std::cerr) {
  out << "usage: ftncfm_ingest -o CACHE [--NAME VALUE]... BAG_OR_FOLDER...\n"
         "a folder stands for every *.bag in it\nparameters:";
  for (const auto& name : ftncfm::ingest::IngestParams::names()) out << " " << name;
  out << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  bool progress_line_open = false;  // a "\r" progress line waits for its newline
  try {
    ftncfm::ingest::IngestParams params;
    std::string output;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "-h" || arg == "--help") {
        usage(std::cout);
        return 0;
      }
      if ((arg == "-o" || arg == "--output") && i + 1 < argc) {
        output = argv[++i];
      } else if (arg.rfind("--", 0) == 0 && i + 1 < argc) {
        params.set(arg.substr(2), {argv[++i]});
      } else if (arg.rfind("-", 0) == 0) {
        usage();
        return 2;
      } else {
        params.bag_paths.push_back(arg);
      }
    }
    if (output.empty()) {
      usage();
      return 2;
    }
    try {
      ftncfm::requireWritableFile("-o", output);  // before reading the bags, not after
    } catch (const std::invalid_argument& e) {
      std::cerr << "ftncfm_ingest: " << e.what() << "\n";
      return 2;
    }
    params.bag_paths = ftncfm::ingest::expandBagPaths(params.bag_paths);
    ftncfm::reportFileSizeLimitAsError();
    const auto result = ftncfm::ingest::ingestBags(
        params, [&progress_line_open](const ftncfm::ingest::IngestProgress& p) {
          std::fprintf(stderr, "\r[ingest] bag %zu/%zu  %zu episodes  %zu samples  %.1f/%.1f MB ",
                       p.bags_done, p.bags_total, p.episodes_done, p.samples, p.bytes_done / 1e6,
                       p.bytes_total / 1e6);
          progress_line_open = true;
        });
    std::fprintf(stderr, "\n");
    progress_line_open = false;
    for (const auto& s : result.report.skipped) {
      std::cerr << "[ingest] skipped " << s.bag << "/" << s.episode << ": " << s.reason << "\n";
    }
    for (const auto& w : result.report.warnings) std::cerr << "[ingest] warning: " << w << "\n";
    const std::string id = ftncfm::saveDatasetCache(result.dataset, output);
    std::cout << result.report.summary() << "\n"
              << "dataset " << id << " -> " << output << "\n";
    return 0;
  } catch (const std::exception& e) {
    if (progress_line_open) std::cerr << "\n";  // the error on a line of its own
    std::cerr << "ftncfm_ingest: " << e.what() << "\n";
    return 1;
  }
}
