#include "ftncfm_ros/parameter.h"

#include <iomanip>
#include <sstream>

namespace ftncfm_ros {
namespace {

std::string scalarText(XmlRpc::XmlRpcValue& v, const std::string& name) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream out;
      out << std::setprecision(17) << static_cast<double>(v);  // round-trips exactly
      return out.str();
    }
    default:
      throw std::invalid_argument("parameter " + name +
                                  ": expected a string, number, boolean or a list of them");
  }
}

}  // namespace

std::vector<std::string> parameterTexts(const XmlRpc::XmlRpcValue& value, const std::string& name) {
  // XmlRpcValue's accessors are non-const; reading does not change it.
  auto& v = const_cast<XmlRpc::XmlRpcValue&>(value);
  std::vector<std::string> texts;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) texts.push_back(scalarText(v[i], name));
  } else {
    texts.push_back(scalarText(v, name));
  }
  return texts;
}

void loadTextParameters(
    const ros::NodeHandle& nh, const std::vector<std::string>& names,
    const std::function<void(const std::string&, const std::vector<std::string>&)>& set) {
  for (const std::string& name : names) {
    XmlRpc::XmlRpcValue value;
    if (!nh.getParam(name, value)) continue;
    const std::string resolved = nh.resolveName(name);
    const std::vector<std::string> texts = parameterTexts(value, resolved);  // names it already
    try {
      set(name, texts);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(resolved + ": " + error.what());
    }
  }
}

}  // namespace ftncfm_ros
