// Checks a serialized ROS message of a type ingest decodes against the bytes it has, before
// roscpp deserializes it: roscpp resizes a vector to whatever its length field says, so a corrupt
// length ends in std::bad_alloc or a buffer overrun with no context. Each length is checked
// against the bytes that remain first. Internal to ftncfm_ingest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace ftncfm::ingest {

// True for the types checkSerializedBounds knows (sensor_msgs/Image, CompressedImage, JointState,
// Joy, std_msgs/String, Float32MultiArray, Float64MultiArray, tf2_msgs/TFMessage).
bool hasKnownLayout(const std::string& datatype);

// Throws std::invalid_argument ("corrupt sensor_msgs/JointState message: ...") when a length
// field asks for more bytes than remain, or the message is shorter than its fixed fields.
void checkSerializedBounds(const std::string& datatype, const uint8_t* data, size_t size);

}  // namespace ftncfm::ingest
