#include "ftncfm_ingest/sample_bag_writer.h"

#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "ftncfm_core/bag_layout.h"

namespace ftncfm::ingest {
namespace {

std_msgs::String text(const std::string& s) {
  std_msgs::String msg;
  msg.data = s;
  return msg;
}

// Connection header that makes `rosbag play` re-publish the topic latched, as the recorder writes
// /task and /instruction (rosbag takes a given header as the whole connection header).
boost::shared_ptr<ros::M_string> latchedStringHeader(const std::string& callerid) {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype<std_msgs::String>();
  (*header)["md5sum"] = ros::message_traits::md5sum<std_msgs::String>();
  (*header)["message_definition"] = ros::message_traits::definition<std_msgs::String>();
  (*header)["callerid"] = callerid;
  (*header)["latching"] = "1";
  return header;
}

void check(const std::vector<Sample>& samples, const std::vector<std::string>& state_names) {
  if (samples.empty()) throw std::invalid_argument("sample bag: no samples");
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    const std::string where = "sample bag: sample " + std::to_string(k);
    if (s.task.empty()) throw std::invalid_argument(where + " has no task");
    if (s.obs.instruction.empty()) throw std::invalid_argument(where + " has no instruction");
    if (s.obs.state.size() != state_names.size()) {
      throw std::invalid_argument(where + " has " + std::to_string(s.obs.state.size()) +
                                  " state entries for " + std::to_string(state_names.size()) +
                                  " state names");
    }
    const Image& image = s.obs.image;
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
      throw std::invalid_argument(where + " has an image of " + std::to_string(image.width) + "x" +
                                  std::to_string(image.height) + " with " +
                                  std::to_string(image.rgb.size()) + " bytes");
    }
  }
}

rosbag::compression::CompressionType compressionOf(const std::string& name) {
  if (name == "none") return rosbag::compression::Uncompressed;
  if (name == "lz4") return rosbag::compression::LZ4;
  if (name == "bz2") return rosbag::compression::BZ2;
  throw std::invalid_argument("unknown bag compression '" + name + "' (expected none, lz4 or bz2)");
}

}  // namespace

void writeSampleBag(const std::string& path, const std::vector<Sample>& samples,
                    const std::vector<std::string>& state_names, const SampleBagOptions& options) {
  check(samples, state_names);
  const auto compression = compressionOf(options.compression);
  if (!(options.episode_gap_s > 0.0) || !(options.start_s > 0.0)) {
    throw std::invalid_argument("sample bag: start and episode gap must be positive");
  }
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  // Same directory as the target, so the rename is atomic; ".partial" keeps the ".bag" name out of
  // globs that pick up recordings.
  const std::string tmp = path + ".partial" + std::to_string(::getpid());
  // A bag whose file failed (a full disk, a file-size limit) throws again from every close(), so
  // from its destructor too, which would end the process: such a bag is never destroyed (its file
  // is emptied and removed below, so the leak holds no disk space).
  auto owned = std::make_unique<rosbag::Bag>();
  rosbag::Bag& bag = *owned;
  try {
    bag.open(tmp, rosbag::bagmode::Write);
    bag.setCompression(compression);
    for (size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      const auto index = static_cast<uint32_t>(k);
      const ros::Time t(options.start_s + static_cast<double>(k) * options.episode_gap_s);
      bag.write(bag_layout::kEpisodeTopic, t, text(bag_layout::episodeStartMarker(index)));
      const auto latched = latchedStringHeader(options.callerid);
      bag.write(bag_layout::kTaskTopic, t, text(s.task), latched);
      bag.write(bag_layout::kInstructionTopic, t, text(s.obs.instruction), latched);

      std_msgs::Header header;
      header.stamp = t;
      header.frame_id = "camera";
      sensor_msgs::Image image;
      image.header = header;
      image.width = static_cast<uint32_t>(s.obs.image.width);
      image.height = static_cast<uint32_t>(s.obs.image.height);
      image.encoding = "rgb8";
      image.step = image.width * 3;
      image.data = s.obs.image.rgb;
      bag.write(bag_layout::kImageTopic, t, image);

      sensor_msgs::JointState joints;
      joints.header.stamp = t;
      joints.name = state_names;
      joints.position.assign(s.obs.state.begin(), s.obs.state.end());
      joints.velocity.assign(s.obs.state.size(), 0.0);
      bag.write(bag_layout::kJointStatesTopic, t, joints);

      sensor_msgs::Joy action;
      action.header.stamp = t;
      action.header.frame_id = "world";
      action.axes = s.action;
      bag.write(bag_layout::kActionTopic, t, action);

      bag.write(bag_layout::kEpisodeTopic, t, text(bag_layout::episodeEndMarker(index, true)));
    }
    bag.close();
    fs::rename(tmp, target);
  } catch (const std::exception& error) {
    if (bag.isOpen()) static_cast<void>(owned.release());
    std::error_code ignored;
    fs::resize_file(tmp, 0, ignored);
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write bag " + path + ": " + error.what());
  }
}

}  // namespace ftncfm::ingest
