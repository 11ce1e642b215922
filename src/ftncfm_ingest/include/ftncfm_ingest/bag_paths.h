// Bag arguments as users give them: files and folders, mixed. A folder stands for its *.bag files
// (not recursive), sorted by name so every run reads them in the same order.
#pragma once

#include <string>
#include <vector>

namespace ftncfm::ingest {

// Files are kept as given, in place; each folder is replaced by its sorted *.bag files. Throws
// std::invalid_argument naming the path when it does not exist or a folder holds no bag.
std::vector<std::string> expandBagPaths(const std::vector<std::string>& paths);

}  // namespace ftncfm::ingest
