// The project's one content hash: FNV-1a 64 (http://www.isthe.com/chongo/tech/comp/fnv/).
// Data set ids, checkpoint ids and blob names use the standard offset basis. A few identities that
// recorded bags and committed results depend on (the validation split order, the seeded scene
// layouts, the scene spec hash) were made with a basis that lost its last digit; they keep it, by
// name, so every recording and result stays valid (test_checksum pins their outputs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace ftncfm {

constexpr uint64_t kFnv1a64OffsetBasis = 14695981039346656037ull;
constexpr uint64_t kFnv1a64LegacyBasis = 1469598103934665603ull;  // see above; do not use anew
constexpr uint64_t kFnv1a64Prime = 1099511628211ull;

// FNV-1a 64 of n bytes, starting from `basis`; pass a previous result as basis to hash in pieces.
// (uint8_t, not void: a string literal must not bind here with the basis taken for its length.)
uint64_t fnv1a64(const uint8_t* data, size_t n, uint64_t basis = kFnv1a64OffsetBasis);
inline uint64_t fnv1a64(std::string_view bytes, uint64_t basis = kFnv1a64OffsetBasis) {
  return fnv1a64(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), basis);
}

// 16 lowercase hex digits.
std::string hex64(uint64_t value);

// FNV-1a 64 (standard basis) of a file's bytes as 16 hex digits; throws naming the file.
std::string fileChecksum(const std::string& path);

}  // namespace ftncfm
