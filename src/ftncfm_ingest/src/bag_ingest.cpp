// Streams bags through rosbag::View, one episode at a time: only the current episode's
// (already resized) images are held, so memory does not grow with the bag.
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <boost/make_shared.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "ftncfm_ingest/episode_assembly.h"
#include "ftncfm_ingest/image_decode.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/numeric_field_reader.h"
#include "ftncfm_ingest/task_resolver.h"
#include "ftncfm_ingest/validation_split.h"
#include "rosbag_messages.h"
#include "serialized_bounds.h"

namespace ftncfm::ingest {
namespace {

std::string describe(const std::string& bag, const std::string& topic, double time_s,
                     const std::string& problem) {
  std::string where;
  if (!bag.empty()) where += "bag '" + bag + "'";
  if (!topic.empty()) where += std::string(where.empty() ? "" : ", ") + "topic '" + topic + "'";
  if (time_s >= 0) {
    char t[48];
    std::snprintf(t, sizeof(t), "t=%.3f s", time_s);
    where += std::string(where.empty() ? "" : ", ") + t;
  }
  return where.empty() ? problem : where + ": " + problem;
}

}  // namespace

IngestError::IngestError(const std::string& bag, const std::string& topic, double time_s,
                         const std::string& problem)
    : std::runtime_error(describe(bag, topic, time_s, problem)),
      bag_(bag),
      topic_(topic),
      problem_(problem),
      time_s_(time_s) {}

std::string IngestReport::summary() const {
  std::ostringstream out;
  out << bags_read << " bags, " << episodes_read << " episodes (" << episodes_kept << " kept, "
      << skipped.size() << " skipped as bad, " << dropped_failures.size() << " dropped as failed), "
      << samples << " samples, " << steps_unsynced << " unsynced steps, " << warnings.size()
      << " warnings, " << bytes_read / 1e6 << " MB in " << seconds << " s";
  return out.str();
}

namespace {

// A message's serialized bytes, as recorded.
std::vector<uint8_t> messageBytes(const rosbag::MessageInstance& m) {
  std::vector<uint8_t> bytes(m.size());
  ros::serialization::OStream stream(bytes.data(), static_cast<uint32_t>(bytes.size()));
  m.write(stream);
  return bytes;
}

// Deserializes after checking every length field against the bytes the message has (a corrupt
// length would otherwise allocate what it says, or overrun): every decode error becomes an
// std::invalid_argument, which the caller turns into an IngestError with bag, topic, time and
// episode under the bad-episode policy.
template <typename T>
boost::shared_ptr<T> instantiate(const rosbag::MessageInstance& m) {
  const std::vector<uint8_t> bytes = messageBytes(m);
  return boost::make_shared<T>(deserializeChecked<T>(bytes.data(), bytes.size()));
}

namespace fs = std::filesystem;

constexpr int64_t kNoEnd = std::numeric_limits<int64_t>::max();
constexpr uint64_t kProgressEveryMessages = 256;

enum class Role {
  kImage,
  kCompressedImage,
  kJointState,
  kState,  // any type: numbers by path (state_topic, state_fields)
  kAction,
  kInstruction,
  kTask,
  kScene,
  kMarker,
  kTf
};

bool isData(Role r) {
  return r == Role::kImage || r == Role::kCompressedImage || r == Role::kJointState ||
         r == Role::kState || r == Role::kAction;
}

double toSeconds(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// "start <k>" / "end <k> success|failure" on the episode topic.
struct Marker {
  bool start = false;
  uint32_t index = 0;
  bool success = true;
};

Marker parseMarker(const std::string& text) {
  std::istringstream in(text);
  std::string word, index, outcome, extra;
  in >> word >> index >> outcome >> extra;
  Marker m;
  m.start = word == "start";
  const bool digits = !index.empty() && index.find_first_not_of("0123456789") == std::string::npos;
  const bool ok =
      (m.start && outcome.empty()) ||
      (word == "end" && (outcome.empty() || outcome == "success" || outcome == "failure"));
  if (!digits || !ok || !extra.empty() || index.size() > 9) {
    throw std::invalid_argument("episode marker '" + text +
                                "' is not 'start <k>' or 'end <k> success|failure'");
  }
  m.index = static_cast<uint32_t>(std::stoul(index));
  m.success = outcome != "failure";
  return m;
}

struct MarkedSpan {
  uint32_t index = 0;
  int64_t start_ns = 0;
  int64_t end_ns = kNoEnd;  // kNoEnd: the bag ended inside the episode
};

struct OpenEpisode {
  uint32_t index = 0;
  int64_t start_ns = 0;
  bool has_end = true;
  EpisodeStreams streams;
  std::string instruction, task, scene_spec;
  bool has_scene_spec = false;
  bool marked_failure = false;
  bool has_data = false;
  int64_t last_data_ns = 0;
  std::optional<IngestError> bad;
};

struct Context {
  const IngestParams& params;
  const TaskResolver& tasks;
  Dataset& dataset;
  IngestReport& report;
  IngestProgress& progress;
  const IngestProgressCallback& callback;
  const CancelToken* cancel;
  const std::map<std::string, std::string>& instruction_mapping;  // bag basename -> instruction
  uint64_t messages_before = 0;  // messages of the bags already done
};

class BagIngestor {
 public:
  BagIngestor(Context& c, const std::string& path)
      : c_(c), p_(c.params), path_(path), name_(fs::path(path).stem().string()) {}

  void run();

 private:
  void open();
  void resolveTopics();
  std::vector<MarkedSpan> readMarkers();
  void route(const rosbag::MessageInstance& m, Role role, int64_t t);
  void handle(const rosbag::MessageInstance& m, Role role, int64_t t);
  void startEpisode(uint32_t index, int64_t t);
  void finishEpisode();
  void reject(OpenEpisode& ep, const IngestError& error);
  void reportProgress();
  int64_t checkedStamp(const std::string& topic, const ros::Time& stamp, int64_t t);
  void addImage(Image image, int64_t stamp);
  void addJointPosition(const std::string& topic, size_t place, const std::string& name,
                        double position, int64_t stamp);
  const std::string& stateTopic() const {
    return p_.state_topic.empty() ? p_.joint_state_topics.front() : p_.state_topic;
  }
  std::vector<std::string> selectedJoints() const;
  size_t topicRank(const std::string& topic) const;

  [[noreturn]] void fail(const std::string& topic, double t, const std::string& problem) const {
    throw IngestError(path_, topic, t, problem);
  }
  const std::string& requireType(const std::string& topic, const std::set<std::string>& types);

  Context& c_;
  const IngestParams& p_;
  std::string path_, name_;
  RosbagMessages rosbag_messages_;  // before bag_: outlives it, so its close is captured too
  rosbag::Bag bag_;
  std::map<std::string, std::string> types_;           // topic -> datatype, as recorded
  std::map<std::string, std::string> definitions_;     // topic -> message definition text
  std::map<std::string, NumericFieldReader> readers_;  // topics decoded by path (state, action)
  std::string fallback_instruction_;  // for episodes without one: mapping file, else parameter
  std::map<std::string, Role> roles_;
  bool derive_actions_ = false;
  std::optional<OpenEpisode> ep_;
  // Markers mode: the spans, and context messages seen before the next span opens.
  std::vector<MarkedSpan> spans_;
  size_t next_span_ = 0;
  std::string pending_instruction_, pending_task_, pending_scene_;
  bool pending_has_scene_ = false;
  uint32_t next_index_ = 0;
  std::map<std::string, int64_t> last_stamp_;
  uint64_t messages_ = 0, messages_total_ = 0, file_bytes_ = 0, bytes_before_ = 0;
};

void BagIngestor::open() {
  try {
    bag_.open(path_, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    fail("", -1,
         std::string("cannot read the bag (truncated, unindexed or not a bag; `rosbag reindex` "
                     "repairs an unindexed one): ") +
             e.what() + rosbag_messages_.takeAsSuffix());
  }
}

const std::string& BagIngestor::requireType(const std::string& topic,
                                            const std::set<std::string>& types) {
  const std::string& type = types_.at(topic);
  if (!types.count(type)) {
    std::string list;
    for (const auto& t : types) list += (list.empty() ? "" : " or ") + t;
    fail(topic, -1, "has type " + type + ", expected " + list);
  }
  return type;
}

void BagIngestor::resolveTopics() {
  rosbag::View all(bag_);
  if (all.size() == 0) fail("", -1, "the bag is empty (no messages)");
  for (const rosbag::ConnectionInfo* info : all.getConnections()) {
    types_[info->topic] = info->datatype;
    definitions_[info->topic] = info->msg_def;
  }
  const auto addReader = [&](const std::string& topic, const std::vector<std::string>& paths) {
    try {
      readers_.emplace(
          topic,
          NumericFieldReader(MessageDefinition(types_.at(topic), definitions_.at(topic)), paths));
    } catch (const std::invalid_argument& e) {
      fail(topic, -1, e.what());
    }
  };
  const auto has = [&](const std::string& topic) { return !topic.empty() && types_.count(topic); };
  if (has(p_.image_topic)) {
    requireType(p_.image_topic, {"sensor_msgs/Image"});
    roles_[p_.image_topic] = Role::kImage;
  } else if (has(p_.compressed_image_topic)) {
    requireType(p_.compressed_image_topic, {"sensor_msgs/CompressedImage"});
    roles_[p_.compressed_image_topic] = Role::kCompressedImage;
  } else {
    fail(p_.image_topic.empty() ? p_.compressed_image_topic : p_.image_topic, -1,
         "missing topic: neither '" + p_.image_topic + "' nor '" + p_.compressed_image_topic +
             "' is in the bag");
  }
  if (!p_.state_topic.empty()) {
    if (!has(p_.state_topic)) fail(p_.state_topic, -1, "missing topic: no state recorded");
    addReader(p_.state_topic, p_.state_fields);
    roles_[p_.state_topic] = Role::kState;
  } else {
    for (const auto& topic : p_.joint_state_topics) {
      if (!has(topic)) fail(topic, -1, "missing topic: no sensor_msgs/JointState recorded");
      requireType(topic, {"sensor_msgs/JointState"});
      roles_[topic] = Role::kJointState;
    }
  }
  const bool action_recorded = has(p_.action_topic);
  if (p_.action_source == ActionSource::kTopic && !action_recorded) {
    fail(p_.action_topic, -1,
         "missing topic: no action recorded (set action_source: derive to derive actions from "
         "the next state)");
  }
  derive_actions_ = p_.action_source == ActionSource::kDeriveFromState ||
                    (p_.action_source == ActionSource::kAuto && !action_recorded);
  if (!derive_actions_) {
    std::vector<std::string> paths = p_.action_fields;
    if (paths.empty()) {  // the types whose numbers are obvious
      const std::string& type = requireType(
          p_.action_topic,
          {"sensor_msgs/Joy", "std_msgs/Float32MultiArray", "std_msgs/Float64MultiArray"});
      paths = {type == "sensor_msgs/Joy" ? "axes" : "data"};
    }
    addReader(p_.action_topic, paths);
    roles_[p_.action_topic] = Role::kAction;
  }
  const auto mapped = c_.instruction_mapping.find(name_);
  fallback_instruction_ = mapped != c_.instruction_mapping.end() ? mapped->second : p_.instruction;
  const std::set<std::string> text{"std_msgs/String"};
  if (has(p_.instruction_topic)) {
    requireType(p_.instruction_topic, text);
    roles_[p_.instruction_topic] = Role::kInstruction;
  } else if (fallback_instruction_.empty()) {
    fail(p_.instruction_topic, -1,
         "missing topic: no instruction (std_msgs/String) recorded; give one with the "
         "instruction parameter or an instruction_mapping_file entry for '" +
             name_ + "'");
  }
  if (has(p_.task_topic)) {
    requireType(p_.task_topic, text);
    roles_[p_.task_topic] = Role::kTask;
  }
  if (has(p_.scene_spec_topic)) {
    requireType(p_.scene_spec_topic, text);
    roles_[p_.scene_spec_topic] = Role::kScene;
  }
  if (has(p_.tf_topic)) {
    requireType(p_.tf_topic, {"tf2_msgs/TFMessage"});
    roles_[p_.tf_topic] = Role::kTf;
  }
  if (has(p_.episode_topic)) {
    requireType(p_.episode_topic, text);
    roles_[p_.episode_topic] = Role::kMarker;
  } else if (p_.segmentation == Segmentation::kMarkers) {
    fail(p_.episode_topic, -1, "missing topic: segmentation is markers but no markers recorded");
  }
}

std::vector<MarkedSpan> BagIngestor::readMarkers() {
  std::vector<MarkedSpan> spans;
  std::set<uint32_t> seen;
  bool open = false;
  rosbag::View view(bag_, rosbag::TopicQuery(p_.episode_topic));
  for (const rosbag::MessageInstance& m : view) {
    const int64_t t = static_cast<int64_t>(m.getTime().toNSec());
    Marker marker;
    try {
      marker = parseMarker(instantiate<std_msgs::String>(m)->data);
    } catch (const std::invalid_argument& e) {
      fail(p_.episode_topic, toSeconds(t), e.what());
    }
    if (marker.start) {
      if (open) {
        fail(p_.episode_topic, toSeconds(t),
             "'start " + std::to_string(marker.index) + "' while episode " +
                 std::to_string(spans.back().index) + " has no end marker");
      }
      if (!seen.insert(marker.index).second) {
        fail(p_.episode_topic, toSeconds(t),
             "episode " + std::to_string(marker.index) + " starts twice");
      }
      spans.push_back({marker.index, t, kNoEnd});
      open = true;
    } else {
      if (!open || spans.back().index != marker.index) {
        fail(p_.episode_topic, toSeconds(t),
             "'end " + std::to_string(marker.index) + "' without a matching start marker");
      }
      spans.back().end_ns = t;
      open = false;
    }
  }
  return spans;
}

void BagIngestor::run() {
  file_bytes_ = fs::file_size(path_);
  bytes_before_ = c_.progress.bytes_done;
  c_.progress.current_bag = path_;
  open();
  try {
    resolveTopics();
    if (p_.segmentation == Segmentation::kMarkers) spans_ = readMarkers();
    std::vector<std::string> topics;
    for (const auto& [topic, role] : roles_) topics.push_back(topic);
    rosbag::View view(bag_, rosbag::TopicQuery(topics));
    messages_total_ = view.size();
    c_.progress.messages_total += messages_total_;
    for (const rosbag::MessageInstance& m : view) {
      const Role role = roles_.at(m.getTopic());
      route(m, role, static_cast<int64_t>(m.getTime().toNSec()));
      if (++messages_ % kProgressEveryMessages == 0) {
        if (c_.cancel) c_.cancel->throwIfCancelled();
        reportProgress();
      }
    }
  } catch (const rosbag::BagException& e) {
    fail("", -1,
         std::string("cannot read the bag (truncated or corrupt?): ") + e.what() +
             rosbag_messages_.takeAsSuffix());
  }
  if (ep_) finishEpisode();
  for (const auto& line : rosbag_messages_.take()) {
    c_.report.warnings.push_back("bag '" + path_ + "': rosbag: " + line);
  }
  c_.report.bags_read++;
  c_.report.bytes_read += file_bytes_;
  c_.progress.bytes_done = bytes_before_ + file_bytes_;
  reportProgress();
}

void BagIngestor::route(const rosbag::MessageInstance& m, Role role, int64_t t) {
  switch (p_.segmentation) {
    case Segmentation::kPerBag:
      if (!ep_) startEpisode(0, t);
      break;
    case Segmentation::kTimeGap:
      if (ep_ && ep_->has_data && t - ep_->last_data_ns > std::llround(p_.episode_gap_s * 1e9)) {
        finishEpisode();
      }
      if (!ep_) startEpisode(next_index_++, t);
      break;
    case Segmentation::kMarkers:
      while (next_span_ < spans_.size() && t > spans_[next_span_].end_ns) {
        if (ep_) finishEpisode();
        ++next_span_;
      }
      if (next_span_ < spans_.size() && t >= spans_[next_span_].start_ns) {
        if (!ep_) {
          startEpisode(spans_[next_span_].index, spans_[next_span_].start_ns);
          ep_->has_end = spans_[next_span_].end_ns != kNoEnd;
        }
      } else if (role == Role::kInstruction || role == Role::kTask || role == Role::kScene) {
        // Outside any episode: context published just before a start marker belongs to it.
        std::string data;
        try {
          data = instantiate<std_msgs::String>(m)->data;
        } catch (const std::invalid_argument& e) {  // no episode to skip: the bag fails
          throw IngestError(path_, m.getTopic(), toSeconds(t), e.what());
        }
        if (role == Role::kInstruction) pending_instruction_ = trim(data);
        if (role == Role::kTask) pending_task_ = trim(data);
        if (role == Role::kScene) {
          pending_scene_ = data;
          pending_has_scene_ = true;
        }
        return;
      } else {
        return;  // between episodes
      }
      break;
  }
  if (isData(role)) {
    ep_->has_data = true;
    ep_->last_data_ns = t;
  }
  if (ep_->bad) return;  // already rejected: no point decoding the rest
  try {
    handle(m, role, t);
  } catch (const IngestError& e) {
    reject(*ep_, e);
  } catch (const std::invalid_argument& e) {
    reject(*ep_, IngestError(path_, m.getTopic(), toSeconds(t),
                             "episode " + std::to_string(ep_->index) + ": " + e.what()));
  }
}

void BagIngestor::startEpisode(uint32_t index, int64_t t) {
  ep_.emplace();
  ep_->index = index;
  ep_->start_ns = t;
  ep_->instruction = pending_instruction_;
  ep_->task = pending_task_;
  ep_->scene_spec = pending_scene_;
  ep_->has_scene_spec = pending_has_scene_;
  if (roles_.count(p_.tf_topic)) ep_->streams.object_poses.emplace(p_.world_frame);
  pending_instruction_.clear();
  pending_task_.clear();
  pending_scene_.clear();
  pending_has_scene_ = false;
}

int64_t BagIngestor::checkedStamp(const std::string& topic, const ros::Time& stamp, int64_t t) {
  // An unset header stamp falls back to the receive time.
  const int64_t s = stamp.isZero() ? t : static_cast<int64_t>(stamp.toNSec());
  auto [it, first] = last_stamp_.emplace(topic, s);
  const int64_t previous = it->second;
  it->second = s;
  if (!first && s < previous) {
    char text[128];
    std::snprintf(text, sizeof(text), "timestamps go backwards: stamp %.6f s after %.6f s",
                  toSeconds(s), toSeconds(previous));
    throw std::invalid_argument(text);
  }
  return s;
}

void BagIngestor::addImage(Image image, int64_t stamp) {
  if (p_.image_width > 0) image = resizeImage(image, p_.image_width, p_.image_height);
  ep_->streams.image_times.push_back(stamp);
  ep_->streams.images.push_back(std::move(image));
}

size_t BagIngestor::topicRank(const std::string& topic) const {
  const auto& topics = p_.joint_state_topics;
  return static_cast<size_t>(std::find(topics.begin(), topics.end(), topic) - topics.begin());
}

std::vector<std::string> BagIngestor::selectedJoints() const {
  if (!p_.joint_names.empty()) return p_.joint_names;
  return c_.dataset.state_names;  // empty until the first episode fixed them
}

void BagIngestor::addJointPosition(const std::string& topic, size_t place, const std::string& name,
                                   double position, int64_t stamp) {
  const std::vector<std::string> selected = selectedJoints();
  const auto& derived = p_.derived_action_joints;
  const bool wanted = selected.empty() ||
                      std::find(selected.begin(), selected.end(), name) != selected.end() ||
                      std::find(derived.begin(), derived.end(), name) != derived.end();
  if (!wanted) return;
  if (!std::isfinite(position)) {
    throw std::invalid_argument(std::string(std::isnan(position) ? "NaN" : "Inf") +
                                " position of joint '" + name + "'");
  }
  EpisodeStreams& streams = ep_->streams;
  auto [it, added] = streams.joints.try_emplace(name);
  if (added) {
    streams.joint_rank[name] = {topicRank(topic), place};
    const auto rank = [&](const std::string& j) { return streams.joint_rank.at(j); };
    auto& order = streams.joint_order;
    order.insert(std::upper_bound(
                     order.begin(), order.end(), name,
                     [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); }),
                 name);
  }
  it->second.push(stamp, position);
}

void requireFinite(const std::vector<float>& values, const std::string& what) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string(std::isnan(values[i]) ? "NaN" : "Inf") + " in " +
                                  what + " entry " + std::to_string(i));
    }
  }
}

void BagIngestor::handle(const rosbag::MessageInstance& m, Role role, int64_t t) {
  const std::string& topic = m.getTopic();
  OpenEpisode& ep = *ep_;
  switch (role) {
    case Role::kImage: {
      const auto msg = instantiate<sensor_msgs::Image>(m);
      const int64_t stamp = checkedStamp(topic, msg->header.stamp, t);
      addImage(decodeRawImage(msg->encoding, msg->width, msg->height, msg->step, msg->data.data(),
                              msg->data.size()),
               stamp);
      break;
    }
    case Role::kCompressedImage: {
      const auto msg = instantiate<sensor_msgs::CompressedImage>(m);
      const int64_t stamp = checkedStamp(topic, msg->header.stamp, t);
      addImage(decodeCompressedImage(msg->format, msg->data.data(), msg->data.size()), stamp);
      break;
    }
    case Role::kJointState: {
      const auto msg = instantiate<sensor_msgs::JointState>(m);
      const int64_t stamp = checkedStamp(topic, msg->header.stamp, t);
      if (msg->position.size() != msg->name.size()) {
        throw std::invalid_argument(std::to_string(msg->name.size()) + " joint names but " +
                                    std::to_string(msg->position.size()) + " positions");
      }
      for (size_t i = 0; i < msg->name.size(); ++i) {
        addJointPosition(topic, i, msg->name[i], msg->position[i], stamp);
      }
      break;
    }
    case Role::kState: {
      const PickedValues picked = readers_.at(topic).read(messageBytes(m).data(), m.size());
      const int64_t stamp =
          picked.stamp_ns ? checkedStamp(topic, ros::Time().fromNSec(*picked.stamp_ns), t) : t;
      for (size_t i = 0; i < picked.values.size(); ++i) {
        addJointPosition(topic, i, picked.values[i].name, picked.values[i].value, stamp);
      }
      break;
    }
    case Role::kAction: {
      const PickedValues picked = readers_.at(topic).read(messageBytes(m).data(), m.size());
      // Types without a header (multi-arrays) or with an unset stamp: the receive time.
      const int64_t stamp =
          picked.stamp_ns ? checkedStamp(topic, ros::Time().fromNSec(*picked.stamp_ns), t) : t;
      std::vector<float> action;
      for (const auto& v : picked.values) action.push_back(static_cast<float>(v.value));
      requireFinite(action, "action");
      if (!ep.streams.actions.empty() && action.size() != ep.streams.actions.front().size()) {
        throw std::invalid_argument("action has " + std::to_string(action.size()) +
                                    " entries, earlier ones " +
                                    std::to_string(ep.streams.actions.front().size()));
      }
      ep.streams.action_times.push_back(stamp);
      ep.streams.actions.push_back(std::move(action));
      break;
    }
    case Role::kInstruction:
    case Role::kTask: {
      const std::string text = trim(instantiate<std_msgs::String>(m)->data);
      std::string& slot = role == Role::kInstruction ? ep.instruction : ep.task;
      if (!slot.empty() && slot != text) {
        throw std::invalid_argument(
            std::string(role == Role::kInstruction ? "instruction" : "task") +
            " changes within the episode ('" + slot + "', then '" + text +
            "'): check the segmentation");
      }
      slot = text;
      break;
    }
    case Role::kScene:
      if (!ep.has_scene_spec) {
        ep.scene_spec = instantiate<std_msgs::String>(m)->data;
        ep.has_scene_spec = true;
      }
      break;
    case Role::kMarker: {
      const Marker marker = parseMarker(instantiate<std_msgs::String>(m)->data);
      if (!marker.start && !marker.success) ep.marked_failure = true;
      break;
    }
    case Role::kTf: {
      // No stamp order check: several broadcasters interleave on /tf, and tf2 sorts.
      const auto msg = instantiate<tf2_msgs::TFMessage>(m);
      for (const auto& tr : msg->transforms) {
        const auto& q = tr.transform.rotation;
        const auto& p = tr.transform.translation;
        const int64_t stamp =
            tr.header.stamp.isZero() ? t : static_cast<int64_t>(tr.header.stamp.toNSec());
        ep.streams.object_poses->add(tr.header.frame_id, tr.child_frame_id, stamp, {p.x, p.y, p.z},
                                     {q.w, q.x, q.y, q.z});
      }
      break;
    }
  }
}

void BagIngestor::reject(OpenEpisode& ep, const IngestError& error) {
  if (p_.on_bad_episode == OnBadEpisode::kFail) throw error;
  if (!ep.bad) ep.bad = error;
}

void BagIngestor::finishEpisode() {
  OpenEpisode ep = std::move(*ep_);
  ep_.reset();
  c_.report.episodes_read++;
  c_.progress.episodes_done++;
  const std::string episode = std::to_string(ep.index);
  const double start_s = toSeconds(ep.start_ns);
  const auto bad_at = [&](const std::string& topic, double time_s, const std::string& problem) {
    reject(ep, IngestError(path_, topic, time_s, "episode " + episode + ": " + problem));
    c_.report.skipped.push_back({name_, episode, ep.bad->what()});
  };
  const auto bad = [&](const std::string& topic, const std::string& problem) {
    bad_at(topic, start_s, problem);
  };
  if (ep.bad) {
    c_.report.skipped.push_back({name_, episode, ep.bad->what()});
    return;
  }
  if (!ep.has_end) return bad(p_.episode_topic, "no end marker (the bag ends inside it)");
  if (ep.marked_failure && p_.drop_failed_episodes) {
    c_.report.dropped_failures.push_back({name_, episode, "end marker says failure"});
    return;
  }
  if (ep.instruction.empty()) ep.instruction = fallback_instruction_;
  if (ep.instruction.empty()) return bad(p_.instruction_topic, "has no instruction");
  std::string task;
  try {
    task = c_.tasks.resolve(ep.task, ep.instruction);
  } catch (const std::invalid_argument& e) {
    return bad(p_.task_topic, e.what());
  }
  Dataset& d = c_.dataset;
  if (d.state_names.empty()) {
    d.state_names = p_.joint_names.empty() ? ep.streams.joint_order : p_.joint_names;
    if (d.state_names.empty()) return bad(stateTopic(), "has no joint positions");
  }
  StepGrid grid;
  grid.rate_hz = p_.action_rate_hz;
  grid.state_sync = p_.state_sync;
  grid.tolerance_s = p_.sync_tolerance_s;
  grid.state_joints = d.state_names;
  grid.derive_actions = derive_actions_;
  std::vector<std::string> action_names;
  if (derive_actions_) {
    grid.action_joints =
        p_.derived_action_joints.empty() ? d.state_names : p_.derived_action_joints;
    for (const auto& joint : grid.action_joints) action_names.push_back(joint + "_velocity");
  } else if (!ep.streams.actions.empty()) {
    const size_t dim = ep.streams.actions.front().size();
    if (!p_.action_names.empty() && p_.action_names.size() != dim) {
      return bad(p_.action_topic, "actions have " + std::to_string(dim) + " entries but " +
                                      std::to_string(p_.action_names.size()) +
                                      " action_names are given");
    }
    action_names = p_.action_names;
    for (size_t i = action_names.size(); i < dim; ++i)
      action_names.push_back("a" + std::to_string(i));
  }
  if (!d.action_names.empty() && !action_names.empty() && action_names != d.action_names) {
    return bad(derive_actions_ ? stateTopic() : p_.action_topic,
               "action space differs from earlier episodes (" +
                   std::to_string(action_names.size()) + " entries starting '" +
                   action_names.front() + "', earlier " + std::to_string(d.action_names.size()) +
                   " starting '" + d.action_names.front() + "')");
  }
  AssembledEpisode assembled;
  try {
    assembled = assembleEpisode(ep.streams, grid);
  } catch (const PoseLookupError& e) {
    return bad_at(p_.tf_topic, toSeconds(e.timeNs()), e.what());
  } catch (const std::invalid_argument& e) {
    return bad(derive_actions_ ? stateTopic() : p_.action_topic, e.what());
  }
  if (assembled.samples.empty()) {
    return bad("", "no step has an image, a state and an action within sync_tolerance_s");
  }
  if (d.action_names.empty()) d.action_names = action_names;
  bool rebuildable = ep.has_scene_spec;
  const std::string key = name_ + "/" + episode;
  if (rebuildable && !nlohmann::json::accept(ep.scene_spec)) {
    rebuildable = false;
    c_.report.warnings.push_back(
        describe(path_, p_.scene_spec_topic, start_s,
                 "episode " + episode + ": scene spec is not valid JSON; not rebuildable"));
  }
  if (rebuildable) d.scene_specs[key] = ep.scene_spec;
  for (Sample& s : assembled.samples) {
    s.id.bag = name_;
    s.id.episode = ep.index;
    s.task = task;
    s.obs.instruction = ep.instruction;
    s.rebuildable = rebuildable;
    d.samples.push_back(std::move(s));
  }
  c_.report.episodes_kept++;
  c_.report.samples += assembled.samples.size();
  c_.report.steps_unsynced += assembled.steps_unsynced;
  c_.progress.samples = d.samples.size();
  reportProgress();
}

void BagIngestor::reportProgress() {
  if (messages_total_ > 0) {
    c_.progress.bytes_done =
        bytes_before_ +
        static_cast<uint64_t>(static_cast<double>(file_bytes_) * static_cast<double>(messages_) /
                              static_cast<double>(messages_total_));
  }
  c_.progress.messages_done = c_.messages_before + messages_;
  if (c_.callback) c_.callback(c_.progress);
}

}  // namespace

IngestResult ingestBags(const IngestParams& params, const IngestProgressCallback& callback,
                        const CancelToken* cancel) {
  const auto started = std::chrono::steady_clock::now();
  params.validate();
  const TaskResolver tasks(params);
  const std::map<std::string, std::string> instruction_mapping =
      params.instruction_mapping_file.empty()
          ? std::map<std::string, std::string>()
          : readStringMapFile(params.instruction_mapping_file, "instruction mapping file");
  IngestResult result;
  IngestProgress progress;
  std::map<std::string, std::string> stems;
  for (const auto& path : params.bag_paths) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      throw IngestError(path, "", -1,
                        "is a folder, not a bag file (give its bags, or the folder to "
                        "ftncfm_ingest or ingest_node, which take every *.bag in it)");
    }
    if (!fs::exists(path, ec)) throw IngestError(path, "", -1, "bag file does not exist");
    if (!fs::is_regular_file(path, ec)) {
      throw IngestError(path, "", -1, "is not a regular file (a bag is read by seeking)");
    }
    const std::string stem = fs::path(path).stem().string();
    if (!stems.emplace(stem, path).second) {
      throw std::invalid_argument("bags '" + stems[stem] + "' and '" + path +
                                  "' have the same basename, so their sample ids would collide");
    }
    progress.bytes_total += fs::file_size(path);
  }
  progress.bags_total = params.bag_paths.size();
  Dataset& d = result.dataset;
  d.control_rate_hz = params.action_rate_hz;
  Context context{params, tasks, d, result.report, progress, callback, cancel, instruction_mapping};
  for (const auto& path : params.bag_paths) {
    // Before every bag as well as every kProgressEveryMessages messages within one: a bag of one
    // short episode (the benchmark's have under 200 messages) never reached the in-bag check, so
    // an ingest of many small bags could not be cancelled at all.
    if (cancel) cancel->throwIfCancelled();
    const size_t samples_before = d.samples.size();
    const size_t kept_before = result.report.episodes_kept;
    const uint64_t bytes_before = progress.bytes_done;
    try {
      BagIngestor(context, path).run();
    } catch (const IngestError& e) {
      if (params.on_bad_episode == OnBadEpisode::kFail) throw;
      // A bag-level error: nothing of this bag is kept.
      const std::string stem = fs::path(path).stem().string();
      d.samples.resize(samples_before);
      for (auto it = d.scene_specs.begin(); it != d.scene_specs.end();) {
        it = it->first.rfind(stem + "/", 0) == 0 ? d.scene_specs.erase(it) : std::next(it);
      }
      result.report.episodes_kept = kept_before;
      result.report.samples = samples_before;
      result.report.skipped.push_back({stem, "*", e.what()});
      result.report.bags_read++;  // read, found bad: the summary counts it with its bytes
      result.report.bytes_read += fs::file_size(path);
      progress.bytes_done = bytes_before + fs::file_size(path);
      progress.samples = d.samples.size();
    }
    context.messages_before = progress.messages_done;
    progress.bags_done++;
    if (callback) callback(progress);
  }
  result.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (d.samples.empty()) {
    // Every reason, not only the first: each bag may be bad in its own way.
    constexpr size_t kReasonsShown = 8;
    std::string why;
    const auto& skipped = result.report.skipped;
    for (size_t i = 0; i < skipped.size() && i < kReasonsShown; ++i) {
      why += "\n  skipped " + skipped[i].bag + "/" + skipped[i].episode + ": " + skipped[i].reason;
    }
    if (skipped.size() > kReasonsShown) {
      why += "\n  and " + std::to_string(skipped.size() - kReasonsShown) + " more skipped";
    }
    throw IngestError("", "", -1, "no samples: " + result.report.summary() + why);
  }
  splitValidationEpisodes(d, params.validation_fraction, params.seed);
  result.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace ftncfm::ingest
