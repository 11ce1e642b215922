// Checks a serialized ROS message of a type ingest decodes against the bytes it has, before
// roscpp deserializes it: roscpp resizes a vector to whatever its length field says, so a corrupt
// length ends in std::bad_alloc or a buffer overrun with no context. Each length is checked
// against the bytes that remain first. Internal to ftncfm_ingest.
#pragma once

#include <ros/serialization.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftncfm::ingest {

// The bytes a message is recorded as (what deserializeChecked reads back); for tests and the
// synthetic bags that damage them on purpose.
template <typename M>
std::vector<uint8_t> serializedBytes(const M& msg) {
  std::vector<uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::serialize(out, msg);
  return bytes;
}

// True for the types checkSerializedBounds knows (sensor_msgs/Image, CompressedImage, JointState,
// Joy, std_msgs/String, Float32MultiArray, Float64MultiArray, tf2_msgs/TFMessage).
bool hasKnownLayout(const std::string& datatype);

// Throws std::invalid_argument ("corrupt sensor_msgs/JointState message: ...") when a length
// field asks for more bytes than remain, or the message is shorter than its fixed fields.
void checkSerializedBounds(const std::string& datatype, const uint8_t* data, size_t size);

// A message of a known type from its serialized bytes, lengths checked first: every failure is
// an std::invalid_argument saying what (ingest adds bag, topic, time and episode).
template <typename T>
T deserializeChecked(const uint8_t* data, size_t size) {
  const std::string type = ros::message_traits::DataType<T>::value();
  checkSerializedBounds(type, data, size);
  T msg;
  try {
    ros::serialization::IStream in(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
    ros::serialization::deserialize(in, msg);
  } catch (const std::exception& e) {  // ros::serialization::StreamOverrunException & co.
    throw std::invalid_argument("cannot deserialize a " + type + ": " + e.what());
  }
  return msg;
}

}  // namespace ftncfm::ingest
