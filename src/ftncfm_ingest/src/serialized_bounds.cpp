#include "serialized_bounds.h"

#include <cstring>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

// Walks the ROS 1 serialization: little-endian fixed fields, uint32 lengths before strings and
// variable arrays.
class Walker {
 public:
  Walker(const std::string& type, const uint8_t* data, size_t size)
      : type_(type), data_(data), size_(size) {}

  void skip(size_t bytes, const char* what) {
    if (bytes > size_ - at_) {
      fail(std::string(what) + " needs " + std::to_string(bytes) + " bytes at offset " +
           std::to_string(at_) + ", only " + std::to_string(size_ - at_) + " remain");
    }
    at_ += bytes;
  }
  uint32_t length(const char* what) {
    if (size_ - at_ < 4) fail(std::string("message ends inside the length of ") + what);
    uint32_t n = 0;
    std::memcpy(&n, data_ + at_, 4);  // ROS serialization is little-endian, as is x86-64
    at_ += 4;
    return n;
  }
  void array(size_t element_bytes, const char* what) {
    const uint64_t n = length(what);
    if (n > (size_ - at_) / element_bytes) {
      fail(std::string(what) + " of " + std::to_string(n) + " entries needs " +
           std::to_string(n * element_bytes) + " bytes, only " + std::to_string(size_ - at_) +
           " remain");
    }
    at_ += static_cast<size_t>(n) * element_bytes;
  }
  void string(const char* what) { array(1, what); }
  void stringArray(const char* what) {
    const uint64_t n = length(what);
    if (n > (size_ - at_) / 4) {  // every string has at least its 4-byte length
      fail(std::string(what) + " of " + std::to_string(n) + " strings cannot fit in the " +
           std::to_string(size_ - at_) + " bytes that remain");
    }
    for (uint64_t i = 0; i < n; ++i) string(what);
  }
  void header() {
    skip(4 + 8, "header seq and stamp");
    string("header frame_id");
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::invalid_argument("corrupt " + type_ + " message (" + std::to_string(size_) +
                                " bytes): " + problem);
  }
  const std::string& type_;
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

void multiArrayLayout(Walker& w) {
  const uint32_t dims = w.length("layout dim");
  for (uint32_t i = 0; i < dims; ++i) {
    w.string("layout dim label");
    w.skip(8, "layout dim size and stride");
  }
  w.skip(4, "layout data_offset");
}

}  // namespace

bool hasKnownLayout(const std::string& t) {
  return t == "sensor_msgs/Image" || t == "sensor_msgs/CompressedImage" ||
         t == "sensor_msgs/JointState" || t == "sensor_msgs/Joy" || t == "std_msgs/String" ||
         t == "std_msgs/Float32MultiArray" || t == "std_msgs/Float64MultiArray" ||
         t == "tf2_msgs/TFMessage";
}

void checkSerializedBounds(const std::string& t, const uint8_t* data, size_t size) {
  Walker w(t, data, size);
  if (t == "sensor_msgs/Image") {
    w.header();
    w.skip(8, "height and width");
    w.string("encoding");
    w.skip(1 + 4, "is_bigendian and step");
    w.array(1, "data");
  } else if (t == "sensor_msgs/CompressedImage") {
    w.header();
    w.string("format");
    w.array(1, "data");
  } else if (t == "sensor_msgs/JointState") {
    w.header();
    w.stringArray("name");
    w.array(8, "position");
    w.array(8, "velocity");
    w.array(8, "effort");
  } else if (t == "sensor_msgs/Joy") {
    w.header();
    w.array(4, "axes");
    w.array(4, "buttons");
  } else if (t == "std_msgs/String") {
    w.string("data");
  } else if (t == "std_msgs/Float32MultiArray" || t == "std_msgs/Float64MultiArray") {
    multiArrayLayout(w);
    w.array(t == "std_msgs/Float32MultiArray" ? 4 : 8, "data");
  } else if (t == "tf2_msgs/TFMessage") {
    const uint32_t n = w.length("transforms");
    for (uint32_t i = 0; i < n; ++i) {  // each one's header stops a huge n at the first overrun
      w.header();
      w.string("child_frame_id");
      w.skip(7 * 8, "translation and rotation");
    }
  }
  // Other types are not decoded by ingest.
}

}  // namespace ftncfm::ingest
