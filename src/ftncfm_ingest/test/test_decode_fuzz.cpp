// The bounded fuzz run of `make test` (no clang needed): the committed libFuzzer corpus and
// seeded mutations of the seed inputs through decodeFuzzInput, the decoding ingest does for
// Image, CompressedImage, JointState, the action types, TFMessage and any type by definition.
// Refusing an input (std::invalid_argument) is fine; any other exception is a bug.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "decode_fuzz.h"

namespace ftncfm::ingest {
namespace {

enum class Outcome { kDecoded, kRefused };

Outcome decode(const std::vector<uint8_t>& input) {
  try {
    decodeFuzzInput(input.data(), input.size());
    return Outcome::kDecoded;
  } catch (const std::invalid_argument&) {
    return Outcome::kRefused;
  }
}

// One to four edits of the kinds that break decoders: bit flips, random bytes, a 4-byte length
// rewritten to a boundary value, truncation, inserted and duplicated bytes.
void mutate(std::vector<uint8_t>& b, std::mt19937_64& rng) {
  static const uint32_t kLengths[] = {0, 1, 2, 7, 0x7F, 0xFF, 0xFFFF, 1u << 30, 0x7FFFFFFF,
                                      0xFFFFFFFF};
  const auto below = [&](size_t n) { return static_cast<size_t>(rng() % std::max<size_t>(n, 1)); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 6) {
      case 0:
        if (b.size() > 1) b[1 + below(b.size() - 1)] ^= static_cast<uint8_t>(1u << (rng() % 8));
        break;
      case 1:
        if (b.size() > 1) b[1 + below(b.size() - 1)] = static_cast<uint8_t>(rng());
        break;
      case 2:
        if (b.size() >= 5) {
          const uint32_t v = kLengths[rng() % std::size(kLengths)];
          std::memcpy(b.data() + 1 + below(b.size() - 4), &v, 4);
        }
        break;
      case 3:
        b.resize(1 + below(b.size()));
        break;
      case 4:
        b.insert(b.begin() + 1 + below(b.size()), static_cast<uint8_t>(rng()));
        break;
      case 5:
        if (b.size() > 2) {
          const size_t at = 1 + below(b.size() - 1);
          const size_t n = 1 + below(std::min<size_t>(16, b.size() - at));
          const std::vector<uint8_t> chunk(b.begin() + at, b.begin() + at + n);
          b.insert(b.begin() + 1 + below(b.size()), chunk.begin(), chunk.end());
        }
        break;
    }
  }
}

TEST(DecodeFuzz, EverySeedDecodes) {
  const auto seeds = fuzzSeedInputs();
  ASSERT_GE(seeds.size(), kFuzzKinds);
  std::vector<bool> kinds(kFuzzKinds, false);
  for (size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_EQ(decode(seeds[i]), Outcome::kDecoded) << "seed " << i;
    kinds[seeds[i][0] % kFuzzKinds] = true;
  }
  for (uint8_t k = 0; k < kFuzzKinds; ++k) EXPECT_TRUE(kinds[k]) << "no seed of kind " << int(k);
}

TEST(DecodeFuzz, TheCommittedCorpusIsRefusedOrDecodedWithoutAnythingElse) {
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(FUZZ_CORPUS_DIR)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<uint8_t> input{std::istreambuf_iterator<char>(in), {}};
    SCOPED_TRACE(entry.path().string());
    decode(input);  // anything but std::invalid_argument fails the test
    ++files;
  }
  EXPECT_GE(files, fuzzSeedInputs().size());
}

TEST(DecodeFuzz, SeededMutationsAreRefusedOrDecodedWithoutAnythingElse) {
  const auto seeds = fuzzSeedInputs();
  constexpr uint64_t kSeed = 15;          // issue 15
  constexpr size_t kMutations = 40000;    // about a second on one core
  std::mt19937_64 rng(kSeed);
  size_t decoded = 0, refused = 0;
  const auto started = std::chrono::steady_clock::now();
  for (size_t i = 0; i < kMutations; ++i) {
    std::vector<uint8_t> input = seeds[i % seeds.size()];
    mutate(input, rng);
    try {
      (decode(input) == Outcome::kDecoded ? decoded : refused)++;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutation " << i << " (seed " << kSeed << ", from seed input "
                    << i % seeds.size() << "): " << e.what();
    }
  }
  // A mutator that never broke anything, or broke everything, would test nothing.
  EXPECT_GT(refused, kMutations / 10);
  EXPECT_GT(decoded, kMutations / 100);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
            30.0);
}

}  // namespace
}  // namespace ftncfm::ingest
