// The decode fuzzers' one entry (the seeded mutation test in `make test`, libFuzzer in
// `make fuzz`): an input is byte 0 choosing a type, then that type's serialized bytes, decoded the
// way ingest decodes them. Internal to ftncfm_ingest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ftncfm::ingest {

// Input byte 0 (mod kFuzzKinds): 0 sensor_msgs/Image (+ decodeRawImage), 1 CompressedImage
// (+ decodeCompressedImage), 2 JointState, 3 Joy (axes), 4 Float32MultiArray (data),
// 5 Float64MultiArray (data), 6 tf2_msgs/TFMessage, 7 any type: "datatype\npath\ndefinition"
// '\0' bytes, read by NumericFieldReader.
constexpr uint8_t kFuzzKinds = 8;

// Decodes one input. Throws std::invalid_argument when the input is refused; anything else
// escaping (another exception, a crash, a hang, a huge allocation) is a bug.
void decodeFuzzInput(const uint8_t* data, size_t size);

// Well-formed inputs of every kind (fuzz_seeds.cpp): the corpus the fuzzers start from.
std::vector<std::vector<uint8_t>> fuzzSeedInputs();

}  // namespace ftncfm::ingest
