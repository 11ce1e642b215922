#include <ros/ros.h>

#include "ftncfm_core/job_files.h"
#include "ftncfm_ingest/ingest_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "ingest_node");
  ftncfm::reportFileSizeLimitAsError();  // a file-size limit is an error naming the file
  ros::NodeHandle private_nh("~");
  return ftncfm::ingest::IngestNode(private_nh).run();
}
