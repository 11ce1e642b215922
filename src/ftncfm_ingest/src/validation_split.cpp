#include "ftncfm_ingest/validation_split.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "ftncfm_core/checksum.h"

namespace ftncfm::ingest {
namespace {

// FNV-1a over the text, then a splitmix64 finalizer: a portable, seedable order. The legacy basis
// keeps every recorded data set's split as it was (checksum.h).
uint64_t episodeRank(uint64_t seed, const std::string& key) {
  uint64_t h = fnv1a64(key, kFnv1a64LegacyBasis ^ seed);
  h += 0x9e3779b97f4a7c15ull;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

}  // namespace

void splitValidationEpisodes(Dataset& dataset, double fraction, uint64_t seed) {
  using Episode = std::pair<std::string, uint32_t>;  // (bag, episode)
  std::map<std::string, std::map<Episode, std::vector<size_t>>> by_task;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    const Sample& s = dataset.samples[i];
    by_task[s.task][{s.id.bag, s.id.episode}].push_back(i);
  }
  std::vector<bool> held_out(dataset.samples.size(), false);
  for (const auto& [task, episodes] : by_task) {
    const size_t n = episodes.size();
    size_t n_val = static_cast<size_t>(std::llround(fraction * static_cast<double>(n)));
    if (fraction > 0 && n >= 2) n_val = std::max<size_t>(n_val, 1);
    n_val = std::min(n_val, n - 1);
    std::vector<std::tuple<uint64_t, const Episode*>> ranked;
    for (const auto& [episode, indices] : episodes) {
      ranked.emplace_back(
          episodeRank(seed, task + '\n' + episode.first + '\n' + std::to_string(episode.second)),
          &episode);
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) < std::get<0>(b)
                                              : *std::get<1>(a) < *std::get<1>(b);
    });
    for (size_t r = 0; r < n_val; ++r) {
      for (size_t i : episodes.at(*std::get<1>(ranked[r]))) held_out[i] = true;
    }
  }
  dataset.train_indices.clear();
  dataset.validation_indices.clear();
  for (size_t i = 0; i < held_out.size(); ++i) {
    (held_out[i] ? dataset.validation_indices : dataset.train_indices).push_back(i);
  }
}

}  // namespace ftncfm::ingest
