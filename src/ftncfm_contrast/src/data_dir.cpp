#include "ftncfm_contrast/data_dir.h"

#ifndef FTNCFM_CONTRAST_DATA_DIR
#error "FTNCFM_CONTRAST_DATA_DIR must name the package's data folder (set by CMakeLists.txt)"
#endif

namespace ftncfm {
namespace contrast {

std::string defaultDataDir() { return FTNCFM_CONTRAST_DATA_DIR; }

}  // namespace contrast
}  // namespace ftncfm
