// The one way ftncfm nodes read ROS parameters (after fuse's parameter.h): typed values with a
// default and a check that names the resolved parameter, and text values for the option tables
// that the command-line tools share (ingest, training), so a node and its CLI parse alike.
#pragma once

#include <ros/node_handle.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftncfm_ros {

// The parameter's value, or `fallback` when it is not set.
template <typename T>
T getParam(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value = fallback;
  nh.param(name, value, fallback);
  return value;
}

// As getParam, and throws std::invalid_argument naming the parameter unless the value is > 0.
template <typename T>
T getPositiveParam(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  const T value = getParam(nh, name, fallback);
  if (!(value > 0)) {
    throw std::invalid_argument("parameter " + nh.resolveName(name) + " must be positive");
  }
  return value;
}

// A scalar parameter value as text: strings as they are, booleans as true/false, numbers so that
// they read back exactly. A list gives one text per element. Throws naming the parameter for
// structs and other types.
std::vector<std::string> parameterTexts(const XmlRpc::XmlRpcValue& value, const std::string& name);

// For every name in `names` that is set under nh, calls set(name, texts). Errors from `set` are
// rethrown as std::invalid_argument prefixed with the resolved parameter name.
void loadTextParameters(
    const ros::NodeHandle& nh, const std::vector<std::string>& names,
    const std::function<void(const std::string&, const std::vector<std::string>&)>& set);

}  // namespace ftncfm_ros
