// Writes the tiny influence fixture (toy data set cache + fresh guide checkpoint) into a directory,
// for scripts that test the nodes outside gtest (test/two_hosts_netns.sh).
#include <iostream>

#include "ftncfm_core/help_request.h"
#include "influence_test_data.h"

int main(int argc, char** argv) {
  const char* usage = "usage: make_influence_fixture DIR (writes the data set and guide there)\n";
  if (ftncfm::printUsageIfHelpRequested(argc, argv, usage)) return 0;
  if (argc != 2) {
    std::cerr << usage;
    return 2;
  }
  const auto files = ftncfm::test::writeModelFixture(argv[1]);
  std::cout << files.dataset_path << "\n" << files.model_path << "\n";
  return 0;
}
