// Node side of IngestParams: every parameter named in IngestParams::names() is read from the
// node's private namespace, as text, so the ROS and command-line paths share one parser.
#include "ftncfm_ingest/ingest_params.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm::ingest {

void IngestParams::loadFromROS(const ros::NodeHandle& nh) {
  ftncfm_ros::loadTextParameters(
      nh, names(), [this](const std::string& name, const std::vector<std::string>& values) {
        set(name, values);
      });
}

}  // namespace ftncfm::ingest
