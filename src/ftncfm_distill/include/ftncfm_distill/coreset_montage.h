// The coreset montage of the docs (issue 14): per task family, synthetic coreset samples next to
// their nearest real sample and the real sample they were initialised from. Torch-free: only
// ftncfm_core's data set cache and OpenCV (text and the PNG), so the ftncfm_coreset_montage tool
// loads no LibTorch.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/sample.h"

namespace ftncfm {
namespace distill {

// What the montage reads of one manifest sample (coreset_export.h's ManifestEntry).
struct MontageSample {
  std::string id;  // in the coreset cache: "<bag basename>/<k>/0"
  std::string task;
  std::string nearest_id;  // in the source data set cache
  double nearest_distance = 0.0;
  std::string init_id;  // in the source data set cache; "" when not initialised from a real sample
};

// The benchmark family of a task name, as scripts/coreset_rows_table.py names them: "reach",
// "push", "pick/place" (pick_* and place_*); any other task: the name's first word (up to '_').
std::string taskFamily(const std::string& task);

// Order of the families: reach, push, pick/place, then any other by name.
bool familyBefore(const std::string& a, const std::string& b);

struct MontageManifest {
  std::string dataset_id;  // "dataset" -> "id" ("" when absent)
  std::vector<MontageSample> samples;
};

// A coreset manifest.json (ftncfm_distill's); throws std::runtime_error naming the file when it is
// missing, not JSON, not a coreset manifest, or a sample lacks a field.
MontageManifest readMontageManifest(const std::string& path);

struct MontageFamily {
  std::string family;
  size_t samples = 0;                    // the family's samples in the manifest
  double median_nearest_distance = 0.0;  // over all of them
  std::vector<MontageSample> shown;      // the seeded choice, in manifest order
};

// Groups by family (familyBefore order) and draws up to per_family samples of each uniformly
// without replacement; the draw of a family depends only on (seed, family, its samples).
std::vector<MontageFamily> chooseMontageSamples(const std::vector<MontageSample>& samples,
                                                int per_family, uint64_t seed);

// One column triple; init may be null (drawn as an empty tile labelled "no real init").
struct MontageTriple {
  MontageSample sample;
  const Image* synthetic = nullptr;
  const Image* nearest = nullptr;
  const Image* init = nullptr;
};

struct MontageBlock {
  std::string title;  // the family line above the block
  std::vector<MontageTriple> triples;
};

// Layout, in output pixels. Every tile is a cell of the largest image's size times the scale
// (images upscaled by pixel replication at the cell's top left), then kMontageLabelHeight of
// labels. A block: kMontageHeaderHeight of title, then one row of triples, the tiles of a triple
// kMontagePad apart, triples kMontageTripleGap apart; kMontagePad around and between blocks.
constexpr int kMontagePad = 4;
constexpr int kMontageTripleGap = 14;
constexpr int kMontageLabelHeight = 26;
constexpr int kMontageHeaderHeight = 18;

struct MontageTile {
  int x = 0, y = 0, width = 0, height = 0;  // the upscaled image's rectangle in the montage
};

struct Montage {
  Image image;  // rgb8
  // Per block, per triple: synthetic, nearest, init.
  std::vector<std::vector<std::array<MontageTile, 3>>> tiles;
};

// Throws std::invalid_argument on no blocks, an empty block, scale < 1, or an image whose buffer
// does not match its size.
Montage composeMontage(const std::vector<MontageBlock>& blocks, int scale);

// PNG (or whatever the extension names) through cv::imwrite; creates missing parent directories;
// throws std::runtime_error naming the file.
void writeMontageImage(const Image& image, const std::string& path);

// How far synthesis moved an image, for the summary (issue 14's investigation): the mean absolute
// pixel difference of two equally sized images, in [0, 1]; throws std::invalid_argument on sizes
// that differ.
double meanAbsoluteDifference(const Image& a, const Image& b);

// High-frequency content: the mean absolute 4-neighbour Laplacian over the interior pixels and
// channels, as a fraction of the full intensity range (255 = 1; 0 for an image under 3 x 3).
double meanAbsoluteLaplacian(const Image& image);

// How far synthesis moved a vector field (the state or the action) from the real samples it
// started from, per dimension (lab log entry 16: the real-validation loss does not see it).
class VectorDrift {
 public:
  // Throws std::invalid_argument when the two differ in size or differ from earlier pairs.
  void add(const std::vector<float>& synthetic, const std::vector<float>& init);
  size_t count() const { return count_; }
  // The mean absolute difference per dimension in units of that dimension's standard deviation
  // (`stds`, one per dimension; a dimension with std 0 gives the raw difference).
  std::vector<double> meanAbsDifferenceInStd(const std::vector<double>& stds) const;
  // Per dimension, the fraction of pairs whose signs are opposite (init * synthetic < 0; a zero on
  // either side is no flip).
  std::vector<double> signFlipFraction() const;

 private:
  std::vector<double> abs_difference_, flips_;
  size_t count_ = 0;
};

// The population standard deviation of every state (or action) dimension over the data set's
// training samples; empty for a data set without them.
std::vector<double> trainingStateStds(const Dataset& data);
std::vector<double> trainingActionStds(const Dataset& data);

struct CoresetMontageSpec {
  std::string manifest_path, coreset_path, dataset_path, out_path;
  int per_family = 4;
  uint64_t seed = 42;
  int scale = 3;
};

struct CoresetMontageResult {
  Montage montage;
  std::vector<MontageFamily> families;
  // One line: the file, and per family samples, shown, median nearest distance and, over every
  // sample initialised from a real one, the mean absolute difference from that init and the mean
  // absolute Laplacian of the synthetic images and of their inits, and the states' and actions'
  // VectorDrift from their inits (in units of the data set's training stds; the names at the top).
  std::string summary_json;
};

// Reads the manifest and both caches, checks that the coreset cache holds every manifest sample
// (same task) and that the data set cache is the one the manifest names (by id), composes the
// montage and writes it to out_path. Throws std::runtime_error naming the file or the missing id.
CoresetMontageResult makeCoresetMontage(const CoresetMontageSpec& spec);

}  // namespace distill
}  // namespace ftncfm
