#include "ftncfm_sim/object_catalog.h"

#include <map>
#include <stdexcept>

namespace ftncfm {
namespace sim {

namespace {

const std::map<std::string, std::array<double, 4>>& palette() {
  static const std::map<std::string, std::array<double, 4>> p = {
      {"red", {{0.90, 0.10, 0.10, 1}}},    {"green", {{0.10, 0.80, 0.15, 1}}},
      {"blue", {{0.10, 0.25, 0.95, 1}}},   {"yellow", {{0.95, 0.85, 0.10, 1}}},
      {"purple", {{0.65, 0.15, 0.85, 1}}}, {"orange", {{1.00, 0.50, 0.05, 1}}},
      {"white", {{0.92, 0.92, 0.92, 1}}},  {"cyan", {{0.10, 0.85, 0.90, 1}}},
      {"black", {{0.05, 0.05, 0.05, 1}}}};
  return p;
}

ObjectSpec make(const std::string& name, const std::string& shape, const std::string& color) {
  ObjectSpec o;
  o.name = name;
  o.shape = shape;
  o.color = color;
  o.rgba = colorRgba(color);
  o.size = defaultSize(shape);
  return o;
}

}  // namespace

std::array<double, 4> colorRgba(const std::string& color_name) {
  auto it = palette().find(color_name);
  if (it == palette().end()) throw std::invalid_argument("unknown color '" + color_name + "'");
  return it->second;
}

const std::vector<std::string>& colorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& kv : palette()) n.push_back(kv.first);
    return n;
  }();
  return names;
}

std::vector<double> defaultSize(const std::string& shape) {
  if (shape == "cube") return {0.03};
  if (shape == "cylinder") return {0.03, 0.035};
  if (shape == "sphere") return {0.032};
  if (shape == "bowl") return {0.075, 0.04};
  if (shape == "plate") return {0.07, 0.005};
  if (shape == "pad") return {0.06, 0.003};
  throw std::invalid_argument("unknown shape '" + shape + "'");
}

std::string shapeNoun(const std::string& shape) {
  if (shape == "sphere") return "ball";
  return shape;
}

const std::vector<ObjectSpec>& objectPool() {
  static const std::vector<ObjectSpec> pool = {make("red_cube", "cube", "red"),
                                               make("purple_cube", "cube", "purple"),
                                               make("green_cylinder", "cylinder", "green"),
                                               make("yellow_ball", "sphere", "yellow"),
                                               make("blue_plate", "plate", "blue"),
                                               make("white_bowl", "bowl", "white"),
                                               make("orange_pad", "pad", "orange")};
  return pool;
}

ObjectSpec poolObject(const std::string& name) {
  for (const auto& o : objectPool())
    if (o.name == name) return o;
  throw std::invalid_argument("no pool object named '" + name + "'");
}

}  // namespace sim
}  // namespace ftncfm
