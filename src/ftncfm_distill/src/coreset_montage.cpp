#include "ftncfm_distill/coreset_montage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"

namespace ftncfm {
namespace distill {
namespace {

int familyRank(const std::string& family) {
  if (family == "reach") return 0;
  if (family == "push") return 1;
  if (family == "pick/place") return 2;
  return 3;
}

std::string fixed3(double value) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(3) << value;
  return text.str();
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string stringField(const nlohmann::json& sample, const char* name, size_t k,
                        const std::string& path, bool optional = false) {
  const auto it = sample.find(name);
  if (optional && (it == sample.end() || it->is_null())) return "";
  if (it == sample.end() || !it->is_string()) {
    throw std::runtime_error("coreset manifest " + path + ": sample " + std::to_string(k) +
                             " has no string \"" + name + "\"");
  }
  return it->get<std::string>();
}

void checkImage(const Image& image, const std::string& what) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("montage: " + what + " image is " + std::to_string(image.width) +
                                "x" + std::to_string(image.height) + " with " +
                                std::to_string(image.rgb.size()) + " bytes");
  }
}

// `image` upscaled by pixel replication with its top left at (x, y).
MontageTile blit(cv::Mat& canvas, const Image& image, int x, int y, int scale) {
  MontageTile tile{x, y, image.width * scale, image.height * scale};
  for (int r = 0; r < tile.height; ++r) {
    uint8_t* out = canvas.ptr<uint8_t>(y + r) + static_cast<size_t>(x) * 3;
    for (int c = 0; c < tile.width; ++c) {
      const uint8_t* p = image.pixel(c / scale, r / scale);
      out[3 * c] = p[0];
      out[3 * c + 1] = p[1];
      out[3 * c + 2] = p[2];
    }
  }
  return tile;
}

// One line of text in `area` (clipped to it), the font shrunk to fit its width down to a floor.
void label(cv::Mat& canvas, const cv::Rect& area, const std::string& text, int baseline,
           double max_scale, const cv::Scalar& color) {
  cv::Mat roi = canvas(area);
  double scale = max_scale;
  int ignored = 0;
  const int width = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &ignored).width;
  if (width > area.width - 2) scale = std::max(0.25, scale * (area.width - 2) / width);
  cv::putText(roi, text, cv::Point(1, baseline), cv::FONT_HERSHEY_SIMPLEX, scale, color, 1,
              cv::LINE_AA);
}

// The sample with an image that the montage draws; throws std::runtime_error naming the file.
const Sample& sampleOf(const Dataset& data, const std::unordered_map<std::string, size_t>& index,
                       const std::string& id, const std::string& what, const std::string& path) {
  const auto it = index.find(id);
  if (it == index.end()) {
    throw std::runtime_error("data set cache " + path + " has no sample " + id + " (" + what + ")");
  }
  const Sample& sample = data.samples[it->second];
  if (sample.obs.image.empty()) {
    throw std::runtime_error("sample " + id + " in " + path + " has no image (" + what + ")");
  }
  return sample;
}

const Image& imageOf(const Dataset& data, const std::unordered_map<std::string, size_t>& index,
                     const std::string& id, const std::string& what, const std::string& path) {
  return sampleOf(data, index, id, what, path).obs.image;
}

std::unordered_map<std::string, size_t> idIndex(const Dataset& data) {
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < data.samples.size(); ++i) index.emplace(data.samples[i].id.str(), i);
  return index;
}

}  // namespace

std::string taskFamily(const std::string& task) {
  const std::string word = task.substr(0, task.find('_'));
  if (word == "pick" || word == "place") return "pick/place";
  return word;
}

bool familyBefore(const std::string& a, const std::string& b) {
  const int ra = familyRank(a), rb = familyRank(b);
  return ra != rb ? ra < rb : a < b;
}

MontageManifest readMontageManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("coreset manifest " + path + ": cannot open");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("coreset manifest " + path + ": not JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || doc.value("format", std::string()) != "ftncfm_coreset_manifest" ||
      !doc.contains("samples") || !doc["samples"].is_array()) {
    throw std::runtime_error("coreset manifest " + path +
                             ": not an ftncfm_coreset_manifest with a \"samples\" list");
  }
  MontageManifest manifest;
  if (doc.contains("dataset") && doc["dataset"].is_object()) {
    manifest.dataset_id = doc["dataset"].value("id", std::string());
  }
  const nlohmann::json& samples = doc["samples"];
  for (size_t k = 0; k < samples.size(); ++k) {
    const nlohmann::json& s = samples[k];
    if (!s.is_object()) {
      throw std::runtime_error("coreset manifest " + path + ": sample " + std::to_string(k) +
                               " is not an object");
    }
    MontageSample sample;
    sample.id = stringField(s, "id", k, path);
    sample.task = stringField(s, "task", k, path);
    sample.nearest_id = stringField(s, "nearest_real_id", k, path);
    sample.init_id = stringField(s, "init_real_id", k, path, true);
    const auto d = s.find("nearest_real_distance");
    if (d == s.end() || !d->is_number()) {
      throw std::runtime_error("coreset manifest " + path + ": sample " + sample.id +
                               " has no number \"nearest_real_distance\"");
    }
    sample.nearest_distance = d->get<double>();
    manifest.samples.push_back(std::move(sample));
  }
  return manifest;
}

std::vector<MontageFamily> chooseMontageSamples(const std::vector<MontageSample>& samples,
                                                int per_family, uint64_t seed) {
  if (per_family < 1) throw std::invalid_argument("montage: per_family must be at least 1");
  std::map<std::string, std::vector<size_t>, bool (*)(const std::string&, const std::string&)>
      groups(familyBefore);
  for (size_t i = 0; i < samples.size(); ++i) groups[taskFamily(samples[i].task)].push_back(i);
  std::vector<MontageFamily> families;
  for (auto& [family, members] : groups) {
    MontageFamily f;
    f.family = family;
    f.samples = members.size();
    std::vector<double> distances;
    for (size_t i : members) distances.push_back(samples[i].nearest_distance);
    f.median_nearest_distance = median(distances);
    // A partial Fisher-Yates shuffle, its generator seeded from (seed, family) only.
    const uint64_t tag = fnv1a64(family);
    std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                      static_cast<uint32_t>(tag), static_cast<uint32_t>(tag >> 32)};
    std::mt19937_64 rng(seq);
    const size_t k = std::min(members.size(), static_cast<size_t>(per_family));
    for (size_t i = 0; i < k; ++i) {
      const size_t j = i + static_cast<size_t>(rng() % (members.size() - i));
      std::swap(members[i], members[j]);
    }
    std::vector<size_t> chosen(members.begin(), members.begin() + static_cast<std::ptrdiff_t>(k));
    std::sort(chosen.begin(), chosen.end());
    for (size_t i : chosen) f.shown.push_back(samples[i]);
    families.push_back(std::move(f));
  }
  return families;
}

Montage composeMontage(const std::vector<MontageBlock>& blocks, int scale) {
  if (scale < 1) throw std::invalid_argument("montage: scale must be at least 1");
  if (blocks.empty()) throw std::invalid_argument("montage: no blocks");
  int cell_w = 0, cell_h = 0;
  size_t columns = 0;
  for (const MontageBlock& block : blocks) {
    if (block.triples.empty())
      throw std::invalid_argument("montage: block " + block.title + " is empty");
    columns = std::max(columns, block.triples.size());
    for (const MontageTriple& t : block.triples) {
      if (t.synthetic == nullptr || t.nearest == nullptr) {
        throw std::invalid_argument("montage: " + t.sample.id + " lacks an image");
      }
      for (const Image* image : {t.synthetic, t.nearest, t.init}) {
        if (image == nullptr) continue;
        checkImage(*image, t.sample.id);
        cell_w = std::max(cell_w, image->width * scale);
        cell_h = std::max(cell_h, image->height * scale);
      }
    }
  }
  const int triple_w = 3 * cell_w + 2 * kMontagePad;
  const int n = static_cast<int>(columns);
  const int width = 2 * kMontagePad + n * triple_w + (n - 1) * kMontageTripleGap;
  const int block_h = kMontageHeaderHeight + cell_h + kMontageLabelHeight;
  const int height = kMontagePad + static_cast<int>(blocks.size()) * (block_h + kMontagePad);
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), gray(90, 90, 90), empty(225, 225, 225);

  Montage montage;
  int y = kMontagePad;
  for (const MontageBlock& block : blocks) {
    label(canvas, cv::Rect(kMontagePad, y, width - 2 * kMontagePad, kMontageHeaderHeight),
          block.title, 13, 0.45, black);
    const int tile_y = y + kMontageHeaderHeight;
    std::vector<std::array<MontageTile, 3>> row;
    int x = kMontagePad;
    for (const MontageTriple& t : block.triples) {
      const Image* images[3] = {t.synthetic, t.nearest, t.init};
      const std::string heads[3] = {"synthetic " + t.sample.id,
                                    "nearest real, d = " + fixed3(t.sample.nearest_distance),
                                    "initialised from"};
      const std::string ids[3] = {t.sample.task, t.sample.nearest_id,
                                  t.init == nullptr ? "(no real init)" : t.sample.init_id};
      std::array<MontageTile, 3> tiles;
      for (int c = 0; c < 3; ++c) {
        const int cx = x + c * (cell_w + kMontagePad);
        if (images[c] != nullptr) {
          tiles[c] = blit(canvas, *images[c], cx, tile_y, scale);
        } else {
          canvas(cv::Rect(cx, tile_y, cell_w, cell_h)).setTo(empty);
          tiles[c] = MontageTile{cx, tile_y, 0, 0};
        }
        const cv::Rect area(cx, tile_y + cell_h, cell_w, kMontageLabelHeight);
        label(canvas, area, heads[c], 11, 0.35, black);
        label(canvas, area, ids[c], 23, 0.35, gray);
      }
      row.push_back(tiles);
      x += triple_w + kMontageTripleGap;
    }
    montage.tiles.push_back(std::move(row));
    y += block_h + kMontagePad;
  }
  montage.image.width = width;
  montage.image.height = height;
  montage.image.rgb.assign(canvas.data, canvas.data + canvas.total() * 3);
  return montage;
}

void writeMontageImage(const Image& image, const std::string& path) {
  checkImage(image, "the montage");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec)
    throw std::runtime_error("montage " + path + ": cannot create its folder: " + ec.message());
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  bool written = false;
  try {
    written = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("montage " + path + ": " + e.what());
  }
  if (!written) throw std::runtime_error("montage " + path + ": cannot write");
}

double meanAbsoluteDifference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) {
    throw std::invalid_argument("meanAbsoluteDifference: images of different sizes");
  }
  if (a.rgb.empty()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / (255.0 * static_cast<double>(a.rgb.size()));
}

double meanAbsoluteLaplacian(const Image& image) {
  if (image.width < 3 || image.height < 3) return 0.0;
  double sum = 0.0;
  size_t count = 0;
  for (int y = 1; y + 1 < image.height; ++y) {
    for (int x = 1; x + 1 < image.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int v = 4 * image.pixel(x, y)[c] - image.pixel(x - 1, y)[c] -
                      image.pixel(x + 1, y)[c] - image.pixel(x, y - 1)[c] -
                      image.pixel(x, y + 1)[c];
        sum += std::abs(v);
        ++count;
      }
    }
  }
  return sum / (255.0 * static_cast<double>(count));
}

void VectorDrift::add(const std::vector<float>& synthetic, const std::vector<float>& init) {
  if (synthetic.size() != init.size()) {
    throw std::invalid_argument("VectorDrift: a synthetic vector of size " +
                                std::to_string(synthetic.size()) + " against an init of size " +
                                std::to_string(init.size()));
  }
  if (count_ == 0) {
    abs_difference_.assign(init.size(), 0.0);
    flips_.assign(init.size(), 0.0);
  } else if (init.size() != abs_difference_.size()) {
    throw std::invalid_argument("VectorDrift: vectors of size " + std::to_string(init.size()) +
                                " after " + std::to_string(abs_difference_.size()));
  }
  for (size_t d = 0; d < init.size(); ++d) {
    abs_difference_[d] += std::abs(static_cast<double>(synthetic[d]) - init[d]);
    if (static_cast<double>(synthetic[d]) * init[d] < 0.0) flips_[d] += 1.0;
  }
  ++count_;
}

std::vector<double> VectorDrift::meanAbsDifferenceInStd(const std::vector<double>& stds) const {
  if (count_ > 0 && stds.size() != abs_difference_.size()) {
    throw std::invalid_argument("VectorDrift: " + std::to_string(stds.size()) + " stds for " +
                                std::to_string(abs_difference_.size()) + " dimensions");
  }
  std::vector<double> result(abs_difference_.size());
  for (size_t d = 0; d < result.size(); ++d) {
    const double scale = stds[d] > 0.0 ? stds[d] : 1.0;
    result[d] = abs_difference_[d] / static_cast<double>(count_) / scale;
  }
  return result;
}

std::vector<double> VectorDrift::signFlipFraction() const {
  std::vector<double> result(flips_.size());
  for (size_t d = 0; d < result.size(); ++d) result[d] = flips_[d] / static_cast<double>(count_);
  return result;
}

namespace {

// Population std per dimension over the training samples' vectors that `field` picks.
template <typename Field>
std::vector<double> trainingStds(const Dataset& data, Field field) {
  std::vector<double> sum, sum_sq;
  size_t n = 0;
  for (size_t i : data.train_indices) {
    const std::vector<float>& v = field(data.samples.at(i));
    if (n == 0) {
      sum.assign(v.size(), 0.0);
      sum_sq.assign(v.size(), 0.0);
    }
    if (v.size() != sum.size()) throw std::invalid_argument("trainingStds: ragged vectors");
    for (size_t d = 0; d < v.size(); ++d) {
      sum[d] += v[d];
      sum_sq[d] += static_cast<double>(v[d]) * v[d];
    }
    ++n;
  }
  std::vector<double> stds(sum.size());
  for (size_t d = 0; d < stds.size(); ++d) {
    const double mean = sum[d] / static_cast<double>(n);
    stds[d] = std::sqrt(std::max(0.0, sum_sq[d] / static_cast<double>(n) - mean * mean));
  }
  return stds;
}

}  // namespace

std::vector<double> trainingStateStds(const Dataset& data) {
  return trainingStds(data,
                      [](const Sample& s) -> const std::vector<float>& { return s.obs.state; });
}

std::vector<double> trainingActionStds(const Dataset& data) {
  return trainingStds(data, [](const Sample& s) -> const std::vector<float>& { return s.action; });
}

CoresetMontageResult makeCoresetMontage(const CoresetMontageSpec& spec) {
  const MontageManifest manifest = readMontageManifest(spec.manifest_path);
  if (manifest.samples.empty()) {
    throw std::runtime_error("coreset manifest " + spec.manifest_path + ": no samples");
  }
  const Dataset coreset = loadDatasetCache(spec.coreset_path);
  const auto coreset_index = idIndex(coreset);
  for (const MontageSample& s : manifest.samples) {
    const auto it = coreset_index.find(s.id);
    if (it == coreset_index.end()) {
      throw std::runtime_error("coreset cache " + spec.coreset_path + " has no sample " + s.id +
                               " (listed in " + spec.manifest_path + ")");
    }
    const std::string& task = coreset.samples[it->second].task;
    if (task != s.task) {
      throw std::runtime_error("coreset cache " + spec.coreset_path + ": sample " + s.id +
                               " is of task " + task + ", " + spec.manifest_path + " says " +
                               s.task);
    }
  }
  const DatasetCacheInfo info = readDatasetCacheInfo(spec.dataset_path);
  if (!manifest.dataset_id.empty() && info.id != manifest.dataset_id) {
    throw std::runtime_error("data set cache " + spec.dataset_path + " has id " + info.id + "; " +
                             spec.manifest_path + " was made from data set " + manifest.dataset_id);
  }
  const Dataset data = loadDatasetCache(spec.dataset_path);
  const auto data_index = idIndex(data);

  CoresetMontageResult result;
  result.families = chooseMontageSamples(manifest.samples, spec.per_family, spec.seed);
  std::vector<MontageBlock> blocks;
  for (const MontageFamily& f : result.families) {
    MontageBlock block;
    block.title = f.family + ": " + std::to_string(f.shown.size()) + " of " +
                  std::to_string(f.samples) + " coreset samples, median nearest distance " +
                  fixed3(f.median_nearest_distance);
    for (const MontageSample& s : f.shown) {
      MontageTriple t;
      t.sample = s;
      t.synthetic =
          &imageOf(coreset, coreset_index, s.id, "the synthetic sample", spec.coreset_path);
      t.nearest =
          &imageOf(data, data_index, s.nearest_id, "nearest_real_id of " + s.id, spec.dataset_path);
      if (!s.init_id.empty()) {
        t.init =
            &imageOf(data, data_index, s.init_id, "init_real_id of " + s.id, spec.dataset_path);
      }
      block.triples.push_back(std::move(t));
    }
    blocks.push_back(std::move(block));
  }
  result.montage = composeMontage(blocks, spec.scale);
  writeMontageImage(result.montage.image, spec.out_path);

  // Drift from the init and high-frequency content over all of a family's samples, not only the
  // shown ones.
  struct Drift {
    double from_init = 0.0, laplacian_synthetic = 0.0, laplacian_init = 0.0;
    size_t count = 0;
    VectorDrift state, action;
  };
  std::map<std::string, Drift> drift;
  for (const MontageSample& s : manifest.samples) {
    if (s.init_id.empty()) continue;
    const Sample& synthetic_sample =
        sampleOf(coreset, coreset_index, s.id, "the synthetic sample", spec.coreset_path);
    const Sample& init_sample =
        sampleOf(data, data_index, s.init_id, "init_real_id of " + s.id, spec.dataset_path);
    Drift& d = drift[taskFamily(s.task)];
    d.state.add(synthetic_sample.obs.state, init_sample.obs.state);
    d.action.add(synthetic_sample.action, init_sample.action);
    const Image& synthetic = synthetic_sample.obs.image;
    const Image& init = init_sample.obs.image;
    if (synthetic.width != init.width || synthetic.height != init.height) continue;
    d.from_init += meanAbsoluteDifference(synthetic, init);
    d.laplacian_synthetic += meanAbsoluteLaplacian(synthetic);
    d.laplacian_init += meanAbsoluteLaplacian(init);
    ++d.count;
  }
  const std::vector<double> state_stds = trainingStateStds(data);
  const std::vector<double> action_stds = trainingActionStds(data);
  nlohmann::ordered_json families = nlohmann::ordered_json::object();
  for (const MontageFamily& f : result.families) {
    families[f.family] = {{"samples", f.samples},
                          {"shown", f.shown.size()},
                          {"median_nearest_distance", f.median_nearest_distance}};
    const Drift& d = drift[f.family];
    if (d.count > 0) {
      const double n = static_cast<double>(d.count);
      families[f.family]["compared_with_init"] = d.count;
      families[f.family]["mean_abs_difference_from_init"] = d.from_init / n;
      families[f.family]["mean_abs_laplacian_synthetic"] = d.laplacian_synthetic / n;
      families[f.family]["mean_abs_laplacian_init"] = d.laplacian_init / n;
    }
    if (d.state.count() > 0) {
      families[f.family]["state_drift_in_std"] = d.state.meanAbsDifferenceInStd(state_stds);
      families[f.family]["action_drift_in_std"] = d.action.meanAbsDifferenceInStd(action_stds);
      families[f.family]["action_sign_flip_fraction"] = d.action.signFlipFraction();
    }
  }
  const nlohmann::ordered_json summary = {{"montage", spec.out_path},
                                          {"width", result.montage.image.width},
                                          {"height", result.montage.image.height},
                                          {"seed", spec.seed},
                                          {"state_names", data.state_names},
                                          {"action_names", data.action_names},
                                          {"families", families}};
  result.summary_json = summary.dump();
  return result;
}

}  // namespace distill
}  // namespace ftncfm
