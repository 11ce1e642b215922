// libFuzzer target over ingest's message decoding (decode_fuzz.h); built and run by
// scripts/fuzz-ingest.sh (`make fuzz`) with Debian's clang. A refused input is fine; any other
// exception, crash, hang or allocation over the limit is a finding.
#include <stdexcept>

#include "decode_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    ftncfm::ingest::decodeFuzzInput(data, size);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
