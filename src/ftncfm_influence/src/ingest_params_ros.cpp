// Node side of IngestParams: every parameter named in IngestParams::names() is read from the
// node's private namespace, as text, so the ROS and command-line paths share one parser.
#include <ros/ros.h>

#include <sstream>

#include "ftncfm_influence/ingest_params.h"

namespace ftncfm {
namespace {

std::string scalarText(const XmlRpc::XmlRpcValue& v, const std::string& name) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(v));
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(const_cast<XmlRpc::XmlRpcValue&>(v)) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v)));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream out;
      out.precision(17);
      out << static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v));
      return out.str();
    }
    default:
      throw std::invalid_argument("ingest parameter '" + name +
                                  "': expected a string, number, boolean or a list of them");
  }
}

}  // namespace

void IngestParams::loadFromROS(const ros::NodeHandle& nh) {
  for (const std::string& name : names()) {
    XmlRpc::XmlRpcValue value;
    if (!nh.getParam(name, value)) continue;
    std::vector<std::string> values;
    if (value.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      for (int i = 0; i < value.size(); ++i) values.push_back(scalarText(value[i], name));
    } else {
      values.push_back(scalarText(value, name));
    }
    set(name, values);
  }
}

}  // namespace ftncfm
