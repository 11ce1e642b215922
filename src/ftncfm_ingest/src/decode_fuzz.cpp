#include "decode_fuzz.h"

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <string>

#include "ftncfm_ingest/image_decode.h"
#include "ftncfm_ingest/numeric_field_reader.h"
#include "serialized_bounds.h"

namespace ftncfm::ingest {
namespace {

template <typename M>
const NumericFieldReader& readerOf(const std::string& path) {
  static const NumericFieldReader reader(
      MessageDefinition(ros::message_traits::DataType<M>::value(),
                        ros::message_traits::Definition<M>::value()),
      {path});
  return reader;
}

// "datatype\npath\ndefinition" '\0' bytes.
void decodeAnyType(const uint8_t* data, size_t size) {
  const uint8_t* end = data + size;
  const uint8_t* zero = std::find(data, end, uint8_t{0});
  if (zero == end) throw std::invalid_argument("fuzz input: no '\\0' after the definition");
  const std::string head(reinterpret_cast<const char*>(data), zero - data);
  const size_t first = head.find('\n');
  const size_t second = first == std::string::npos ? first : head.find('\n', first + 1);
  if (second == std::string::npos) throw std::invalid_argument("fuzz input: no path line");
  const NumericFieldReader reader(
      MessageDefinition(head.substr(0, first), head.substr(second + 1)),
      {head.substr(first + 1, second - first - 1)});
  reader.read(zero + 1, static_cast<size_t>(end - zero - 1));
}

}  // namespace

void decodeFuzzInput(const uint8_t* data, size_t size) {
  if (size == 0) throw std::invalid_argument("fuzz input: empty");
  const uint8_t* bytes = data + 1;
  const size_t n = size - 1;
  switch (data[0] % kFuzzKinds) {
    case 0: {
      const auto msg = deserializeChecked<sensor_msgs::Image>(bytes, n);
      decodeRawImage(msg.encoding, msg.width, msg.height, msg.step, msg.data.data(),
                     msg.data.size());
      break;
    }
    case 1: {
      const auto msg = deserializeChecked<sensor_msgs::CompressedImage>(bytes, n);
      decodeCompressedImage(msg.format, msg.data.data(), msg.data.size());
      break;
    }
    case 2:
      deserializeChecked<sensor_msgs::JointState>(bytes, n);
      break;
    case 3:
      readerOf<sensor_msgs::Joy>("axes").read(bytes, n);
      break;
    case 4:
      readerOf<std_msgs::Float32MultiArray>("data").read(bytes, n);
      break;
    case 5:
      readerOf<std_msgs::Float64MultiArray>("data").read(bytes, n);
      break;
    case 6:
      deserializeChecked<tf2_msgs::TFMessage>(bytes, n);
      break;
    default:
      decodeAnyType(bytes, n);
      break;
  }
}

}  // namespace ftncfm::ingest
