#include "ftncfm_ingest/bag_paths.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace ftncfm::ingest {

std::vector<std::string> expandBagPaths(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::vector<std::string> bags;
  for (const std::string& path : paths) {
    if (fs::is_directory(path)) {
      std::vector<std::string> in_folder;
      for (const auto& entry : fs::directory_iterator(path)) {
        if (entry.is_regular_file() && entry.path().extension() == ".bag") {
          in_folder.push_back(entry.path().string());
        }
      }
      if (in_folder.empty()) {
        throw std::invalid_argument("bag folder '" + path + "' holds no *.bag file");
      }
      std::sort(in_folder.begin(), in_folder.end());
      bags.insert(bags.end(), in_folder.begin(), in_folder.end());
    } else if (fs::exists(path)) {
      bags.push_back(path);
    } else {
      throw std::invalid_argument("bag path '" + path + "' does not exist");
    }
  }
  return bags;
}

}  // namespace ftncfm::ingest
