#include "ftncfm_ingest/ingest_params.h"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

using Values = std::vector<std::string>;
using Setter = std::function<void(IngestParams&, const Values&)>;

[[noreturn]] void bad(const std::string& name, const std::string& why) {
  throw std::invalid_argument("ingest parameter '" + name + "': " + why);
}

const std::string& one(const std::string& name, const Values& v) {
  if (v.size() != 1) bad(name, "expects one value, got " + std::to_string(v.size()));
  return v.front();
}

double number(const std::string& name, const Values& v) {
  const std::string& text = one(name, v);
  try {
    size_t used = 0;
    const double x = std::stod(text, &used);
    if (used == text.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  bad(name, "'" + text + "' is not a finite number");
}

bool boolean(const std::string& name, const Values& v) {
  const std::string& text = one(name, v);
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  bad(name, "'" + text + "' is not true or false");
}

template <typename Enum>
Enum choice(const std::string& name, const Values& v, const std::map<std::string, Enum>& options) {
  const std::string& text = one(name, v);
  const auto it = options.find(text);
  if (it != options.end()) return it->second;
  std::string list;
  for (const auto& [key, value] : options) list += (list.empty() ? "" : ", ") + key;
  bad(name, "'" + text + "' is not one of: " + list);
}

// Lists may come as several values or as one comma-separated value (command line).
Values list(const Values& v) {
  Values out;
  for (const auto& item : v) {
    size_t start = 0;
    while (start <= item.size()) {
      const size_t comma = item.find(',', start);
      const std::string part =
          item.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!part.empty()) out.push_back(part);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return out;
}

#define TEXT(field)                                                             \
  {                                                                             \
#field, [](IngestParams & p, const Values& v) { p.field = one(#field, v); } \
  }
#define LIST(field)                                                      \
  {                                                                      \
#field, [](IngestParams & p, const Values& v) { p.field = list(v); } \
  }
#define NUMBER(field)                                                              \
  {                                                                                \
#field, [](IngestParams & p, const Values& v) { p.field = number(#field, v); } \
  }

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      LIST(bag_paths),
      TEXT(image_topic),
      TEXT(compressed_image_topic),
      LIST(joint_state_topics),
      TEXT(action_topic),
      TEXT(instruction_topic),
      TEXT(task_topic),
      TEXT(scene_spec_topic),
      TEXT(episode_topic),
      TEXT(tf_topic),
      TEXT(world_frame),
      LIST(joint_names),
      TEXT(state_topic),
      LIST(state_fields),
      NUMBER(action_rate_hz),
      {"state_sync",
       [](IngestParams& p, const Values& v) {
         p.state_sync = choice<StateSync>(
             "state_sync", v, {{"nearest", StateSync::kNearest}, {"linear", StateSync::kLinear}});
       }},
      NUMBER(sync_tolerance_s),
      {"action_source",
       [](IngestParams& p, const Values& v) {
         p.action_source = choice<ActionSource>("action_source", v,
                                                {{"topic", ActionSource::kTopic},
                                                 {"derive", ActionSource::kDeriveFromState},
                                                 {"auto", ActionSource::kAuto}});
       }},
      LIST(action_names),
      LIST(action_fields),
      LIST(derived_action_joints),
      {"image_width",
       [](IngestParams& p, const Values& v) {
         p.image_width = static_cast<int>(number("image_width", v));
       }},
      {"image_height",
       [](IngestParams& p, const Values& v) {
         p.image_height = static_cast<int>(number("image_height", v));
       }},
      {"segmentation",
       [](IngestParams& p, const Values& v) {
         p.segmentation = choice<Segmentation>("segmentation", v,
                                               {{"per_bag", Segmentation::kPerBag},
                                                {"markers", Segmentation::kMarkers},
                                                {"time_gap", Segmentation::kTimeGap}});
       }},
      NUMBER(episode_gap_s),
      {"drop_failed_episodes",
       [](IngestParams& p, const Values& v) {
         p.drop_failed_episodes = boolean("drop_failed_episodes", v);
       }},
      {"task_source",
       [](IngestParams& p, const Values& v) {
         p.task_source = choice<TaskSource>("task_source", v,
                                            {{"auto", TaskSource::kAuto},
                                             {"topic", TaskSource::kTopic},
                                             {"mapping", TaskSource::kMapping},
                                             {"instruction", TaskSource::kInstruction},
                                             {"fixed", TaskSource::kFixed}});
       }},
      TEXT(task_mapping_file),
      TEXT(fixed_task),
      TEXT(instruction_mapping_file),
      TEXT(instruction),
      NUMBER(validation_fraction),
      {"seed",
       [](IngestParams& p, const Values& v) {
         const double x = number("seed", v);
         if (x < 0 || x != std::floor(x)) bad("seed", "must be a non-negative integer");
         p.seed = static_cast<uint64_t>(x);
       }},
      {"on_bad_episode",
       [](IngestParams& p, const Values& v) {
         p.on_bad_episode = choice<OnBadEpisode>(
             "on_bad_episode", v, {{"fail", OnBadEpisode::kFail}, {"skip", OnBadEpisode::kSkip}});
       }},
  };
  return table;
}

#undef TEXT
#undef LIST
#undef NUMBER

}  // namespace

void IngestParams::set(const std::string& name, const std::vector<std::string>& values) {
  const auto it = setters().find(name);
  if (it == setters().end()) bad(name, "unknown parameter");
  it->second(*this, values);
}

const std::vector<std::string>& IngestParams::names() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> out;
    for (const auto& [name, setter] : setters()) out.push_back(name);
    return out;
  }();
  return all;
}

void IngestParams::validate() const {
  if (bag_paths.empty()) bad("bag_paths", "no bag given");
  if (image_topic.empty() && compressed_image_topic.empty()) {
    bad("image_topic", "no image topic (raw or compressed) given");
  }
  if (state_topic.empty() && joint_state_topics.empty()) {
    bad("joint_state_topics", "no JointState topic given (and no state_topic)");
  }
  if (!state_topic.empty() && state_fields.empty()) {
    bad("state_fields", "empty, but state_topic is set: which fields are the state?");
  }
  if (instruction_topic.empty() && instruction.empty() && instruction_mapping_file.empty()) {
    bad("instruction_topic", "empty, and neither instruction nor instruction_mapping_file is set");
  }
  if (!(action_rate_hz > 0)) bad("action_rate_hz", "must be positive");
  if (!(sync_tolerance_s >= 0)) bad("sync_tolerance_s", "must be >= 0");
  if (action_source == ActionSource::kTopic && action_topic.empty()) {
    bad("action_topic", "empty, but action_source is topic");
  }
  if ((image_width == 0) != (image_height == 0) || image_width < 0 || image_height < 0) {
    bad("image_width", "image_width and image_height must both be positive, or both 0");
  }
  if (!tf_topic.empty() && (world_frame.empty() || world_frame == "/")) {
    bad("world_frame", "empty, but tf_topic is set");
  }
  if (segmentation == Segmentation::kMarkers && episode_topic.empty()) {
    bad("episode_topic", "empty, but segmentation is markers");
  }
  if (segmentation == Segmentation::kTimeGap && !(episode_gap_s > 0)) {
    bad("episode_gap_s", "must be positive for segmentation time_gap");
  }
  if (task_source == TaskSource::kTopic && task_topic.empty()) {
    bad("task_topic", "empty, but task_source is topic");
  }
  if (task_source == TaskSource::kMapping && task_mapping_file.empty()) {
    bad("task_mapping_file", "empty, but task_source is mapping");
  }
  if (task_source == TaskSource::kFixed && fixed_task.empty()) {
    bad("fixed_task", "empty, but task_source is fixed");
  }
  if (!(validation_fraction >= 0 && validation_fraction < 1)) {
    bad("validation_fraction", "must be in [0, 1)");
  }
}

}  // namespace ftncfm::ingest
