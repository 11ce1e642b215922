// Numbers picked by dotted paths out of serialized ROS 1 messages of any type, walked by the
// type's MessageDefinition (from the bag), every length checked against the bytes that remain
// before anything is read or allocated. ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_ingest/message_definition.h"

namespace ftncfm::ingest {

struct NamedValue {
  std::string name;  // "pose.position.x", "actual.positions[2]", "twist.linear.y"
  double value = 0.0;
};

struct PickedValues {
  std::vector<NamedValue> values;
  std::optional<int64_t> stamp_ns;  // header.stamp (ns) when the type starts with a set Header
};

class NumericFieldReader {
 public:
  // Each path names a field by dotted names, an entry of an array by [i] ("axes[2]",
  // "points[0].positions"): a number (bool, integers, floats; time and duration in seconds), an
  // array of numbers (every entry), or a message (every number inside it; strings are left out).
  // Throws std::invalid_argument naming the path and the type when it names no field or nothing
  // numeric.
  NumericFieldReader(MessageDefinition definition, const std::vector<std::string>& paths);

  // Values in the order of the paths, within a path in message order. Throws
  // std::invalid_argument "corrupt pkg/Type message (N bytes): ..." when the bytes are not a
  // message of the type (short, a length beyond the end, bytes left over, an [i] beyond an
  // array's end).
  PickedValues read(const uint8_t* data, size_t size) const;

  const MessageDefinition& definition() const { return definition_; }
  const std::vector<std::string>& paths() const { return paths_; }

  struct Pick;  // one step of the compiled paths

 private:
  MessageDefinition definition_;
  std::vector<std::string> paths_;
  std::vector<Pick> root_;
  bool has_header_ = false;
};

struct NumericFieldReader::Pick {
  size_t field = 0;                // index into its type's fields
  std::optional<uint32_t> index;   // [i]; none = every entry of an array
  std::string name;                // the step as written, without [i]
  std::vector<size_t> whole_paths;  // paths that end here (all numbers below)
  std::vector<Pick> sub;            // steps of longer paths
};

}  // namespace ftncfm::ingest
