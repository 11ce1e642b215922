// The two named demonstration data sets ftncfm generates from fixed seeds: "demo" (small, lets
// `make demo` finish in minutes) and "benchmark" (the set quality figures are measured on). Each is
// cached in a directory with a stamp; it is re-recorded only when the stamp (generator version, bag
// format version and the set's parameters) changes.
#pragma once

#include <string>

#include "ftncfm_sim/demo_recorder.h"

namespace ftncfm {
namespace sim {

// Bumped whenever the recorder writes different bags for the same request.
constexpr int kBagFormatVersion = 1;

struct DemoDatasetSpec {
  std::string name;
  RecordRequest request;       // output_dir is filled by ensureDemoDataset
  DemoRecorderParams recorder;
};

DemoDatasetSpec namedDemoDataset(const std::string& name);  // "demo" or "benchmark"; throws otherwise

// The stamp text that identifies a cached set (JSON).
std::string demoDatasetStamp(const DemoDatasetSpec& spec);

// Records the set into dir unless dir already holds it (same stamp); returns whether it recorded.
// A set interrupted midway is recorded again from scratch (the stamp is written last).
bool ensureDemoDataset(const DemoDatasetSpec& spec, const std::string& dir,
                       const ProgressSink& progress, const CancelToken& cancel);

}  // namespace sim
}  // namespace ftncfm
