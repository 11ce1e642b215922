// FNV-1a 64: the published test vectors for the standard basis, streaming equals one pass, and the
// legacy-basis outputs that recorded bags and committed results depend on stay exactly as they
// were.
#include <gtest/gtest.h>

#include <fstream>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/test_support/temp_dir.h"

namespace ftncfm {
namespace {

TEST(Checksum, StandardBasisMatchesPublishedVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(hex64(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
}

TEST(Checksum, HashingInPiecesEqualsOnePass) {
  const std::string text = "the quick brown fox";
  const uint64_t first = fnv1a64(text.substr(0, 7));
  EXPECT_EQ(fnv1a64(text.substr(7), first), fnv1a64(text));
}

TEST(Checksum, LegacyBasisOutputsArePinned) {
  // Computed with the code that made the recorded benchmark bags; a change here would reorder
  // validation splits and rename scene spec hashes of every existing recording.
  EXPECT_EQ(fnv1a64("layout", kFnv1a64LegacyBasis), 0xb9960a6c7a398769ull);
  EXPECT_EQ(fnv1a64("bag_0007.bag/3", kFnv1a64LegacyBasis), 0x6db78f876ec9b563ull);
  EXPECT_NE(kFnv1a64LegacyBasis, kFnv1a64OffsetBasis);
}

TEST(Checksum, FileChecksumIsTheStandardHashOfTheBytes) {
  test::TempDir dir("checksum");
  const std::string path = dir.file("f.bin");
  std::ofstream(path, std::ios::binary) << "foobar";
  EXPECT_EQ(fileChecksum(path), "85944171f73967e8");
  EXPECT_THROW(fileChecksum(dir.file("missing")), std::runtime_error);
}

}  // namespace
}  // namespace ftncfm
