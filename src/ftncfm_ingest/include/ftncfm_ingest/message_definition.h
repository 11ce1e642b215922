// A ROS 1 message definition as a bag stores it for each connection (the full text gendeps writes:
// the main type, then "MSG: pkg/Type" sections of every nested type), parsed so that a message of
// a type not installed here (e.g. control_msgs/JointTrajectoryControllerState) can be walked.
// ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ftncfm::ingest {

enum class FieldKind {
  kBool,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64,
  kString,
  kTime,      // uint32 sec, uint32 nsec; read as seconds
  kDuration,  // int32 sec, int32 nsec; read as seconds
  kMessage
};

struct MessageField {
  std::string name;
  FieldKind kind = FieldKind::kFloat64;
  size_t message = 0;  // kMessage: index into MessageDefinition::types()
  enum class Array { kNone, kVariable, kFixed } array = Array::kNone;
  uint32_t fixed_length = 0;  // Array::kFixed
};

struct MessageType {
  std::string name;  // "pkg/Type"
  std::vector<MessageField> fields;
  // Serialized size when every message of the type has the same one (no strings or variable
  // arrays inside), else 0 with fixed = false; min_size: the fewest bytes any message takes.
  // Both saturate at SIZE_MAX (a definition from a bag may ask for absurd fixed arrays).
  bool fixed = true;
  size_t size = 0;
  size_t min_size = 0;
};

class MessageDefinition {
 public:
  // Throws std::invalid_argument "message definition of pkg/Type, line N: ..." for text that is
  // not a definition, a nested type without its section, or a type that contains itself.
  MessageDefinition(const std::string& datatype, const std::string& text);

  const MessageType& root() const { return types_.front(); }
  const std::vector<MessageType>& types() const { return types_; }
  const MessageType& type(size_t index) const { return types_.at(index); }
  const std::string& datatype() const { return types_.front().name; }

 private:
  std::vector<MessageType> types_;  // [0] = the message's own type
};

// Bytes one element of a field's kind takes when its size does not vary (0 for string, message).
size_t primitiveSize(FieldKind kind);

}  // namespace ftncfm::ingest
