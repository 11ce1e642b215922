// The node's YAML, the library's defaults and the command line agree (ingest_defaults.test).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cstdlib>
#include <string>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace ftncfm::ingest {
namespace {

TEST(IngestDefaults, YamlLibraryAndCommandLineGiveTheSameDataSet) {
  const ros::NodeHandle yaml_ns("/ingest_defaults");
  for (const std::string& name : IngestParams::names()) {
    EXPECT_TRUE(yaml_ns.hasParam(name)) << "config/ingest.yaml lacks " << name;
  }

  test::TempDir tmp("ingest_defaults");
  std::vector<std::string> bags;
  for (uint32_t k = 0; k < 3; ++k) {
    bags.push_back(tmp.file("episode" + std::to_string(k) + ".bag"));
    SyntheticBagWriter writer(bags.back());
    SyntheticEpisode episode;
    episode.index = k;
    episode.steps = 5;
    episode.width = episode.height = 64;  // the default model input: no resize either way
    episode.markers = true;
    writer.write(episode);
    writer.close();
  }

  IngestParams from_yaml;  // what ingest_node does with its parameters
  from_yaml.loadFromROS(yaml_ns);
  from_yaml.bag_paths = bags;
  IngestParams library;
  library.bag_paths = bags;
  const std::string yaml_id = datasetId(ingestBags(from_yaml).dataset);
  const std::string library_id = datasetId(ingestBags(library).dataset);
  EXPECT_EQ(yaml_id, library_id) << "config/ingest.yaml and IngestParams' defaults differ";

  const std::string cache = tmp.file("cli.ftds");
  std::string command = std::string(INGEST_CLI) + " -o " + cache;
  for (const auto& bag : bags) command += " " + bag;
  command += " > " + tmp.file("cli.log") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_EQ(readDatasetCacheInfo(cache).id, library_id)
      << "the command line's defaults differ from IngestParams'";
}

}  // namespace
}  // namespace ftncfm::ingest

int main(int argc, char** argv) {
  ros::init(argc, argv, "test_ingest_defaults");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
