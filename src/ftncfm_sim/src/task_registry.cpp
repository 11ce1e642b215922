#include "ftncfm_sim/task_registry.h"

#include <stdexcept>

namespace ftncfm {
namespace sim {

namespace {

TaskInfo reach(const std::string& name, const std::string& key, const std::string& noun) {
  return {name,
          "reach",
          key,
          "",
          "touch",
          {"touch the " + noun, "reach the " + noun, "move the gripper to the " + noun,
           "tap the " + noun},
          50};
}

TaskInfo push(const std::string& name, const std::string& key, const std::string& key_noun,
              const std::string& ref, const std::string& ref_noun, const std::string& relation,
              const std::string& relation_words) {
  return {name,
          "push",
          key,
          ref,
          relation,
          {"push the " + key_noun + " " + relation_words + " the " + ref_noun,
           "slide the " + key_noun + " " + relation_words + " the " + ref_noun,
           "move the " + key_noun + " " + relation_words + " the " + ref_noun + " by pushing it"},
          80};
}

TaskInfo pickPlace(const std::string& name, const std::string& key, const std::string& key_noun,
                   const std::string& ref, const std::string& ref_noun,
                   const std::string& relation) {
  const std::string prep = relation == "in" ? "in" : "on";
  const std::string prep_to = relation == "in" ? "into" : "onto";
  return {name,
          "pick_place",
          key,
          ref,
          relation,
          {"put the " + key_noun + " " + prep + " the " + ref_noun,
           "place the " + key_noun + " " + prep_to + " the " + ref_noun,
           "pick up the " + key_noun + " and put it " + prep + " the " + ref_noun,
           "move the " + key_noun + " " + prep_to + " the " + ref_noun},
          100};
}

}  // namespace

const std::vector<TaskInfo>& taskRegistry() {
  static const std::vector<TaskInfo> tasks = {
      reach("reach_red_cube", "red_cube", "red cube"),
      reach("reach_yellow_ball", "yellow_ball", "yellow ball"),
      reach("reach_green_cylinder", "green_cylinder", "green cylinder"),
      push("push_red_cube_left_of_plate", "red_cube", "red cube", "blue_plate", "blue plate",
           "left_of", "to the left of"),
      push("push_purple_cube_right_of_bowl", "purple_cube", "purple cube", "white_bowl", "bowl",
           "right_of", "to the right of"),
      push("push_green_cylinder_front_of_pad", "green_cylinder", "green cylinder", "orange_pad",
           "orange pad", "in_front_of", "in front of"),
      pickPlace("pick_ball_into_bowl", "yellow_ball", "yellow ball", "white_bowl", "bowl", "in"),
      pickPlace("place_cylinder_on_plate", "green_cylinder", "green cylinder", "blue_plate",
                "blue plate", "on"),
      pickPlace("place_cube_on_pad", "red_cube", "red cube", "orange_pad", "orange pad", "on"),
  };
  return tasks;
}

const TaskInfo& findTask(const std::string& name) {
  for (const auto& t : taskRegistry())
    if (t.name == name) return t;
  std::string known;
  for (const auto& t : taskRegistry()) known += (known.empty() ? "" : ", ") + t.name;
  throw std::invalid_argument("unknown task '" + name + "' (known: " + known + ")");
}

std::vector<std::string> taskNames() {
  std::vector<std::string> names;
  for (const auto& t : taskRegistry()) names.push_back(t.name);
  return names;
}

}  // namespace sim
}  // namespace ftncfm
