// Where the default lexicon lives.
#pragma once

#include <string>

namespace ftncfm {
namespace contrast {

// The package's data/ folder in the source tree (a compile definition), which tests and tools
// built in the workspace use. ROS nodes should load from the installed share folder instead
// (ros::package::getPath("ftncfm_contrast") + "/data"), which install() fills with the same files.
std::string defaultDataDir();

}  // namespace contrast
}  // namespace ftncfm
