#include "ftncfm_sim/scene_spec.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ftncfm_core/checksum.h"

namespace ftncfm {
namespace sim {

using nlohmann::json;

namespace {

size_t expectedSizeCount(const std::string& shape) {
  if (shape == "cube" || shape == "sphere") return 1;
  if (shape == "cylinder" || shape == "bowl" || shape == "plate" || shape == "pad") return 2;
  return 0;
}

json objectToJson(const ObjectSpec& o) {
  return json{{"name", o.name}, {"shape", o.shape}, {"color", o.color}, {"rgba", o.rgba},
              {"size", o.size}, {"pos", o.pos},     {"quat", o.quat}};
}

json specToJson(const SceneSpec& s) {
  json objects = json::array();
  for (const auto& o : s.objects) objects.push_back(objectToJson(o));
  return json{{"generator_version", s.generator_version},
              {"task", s.task},
              {"seed", s.seed},
              {"instruction", s.instruction},
              {"key_object", s.key_object},
              {"reference_object", s.reference_object},
              {"relation", s.relation},
              {"gripper_start", s.gripper_start},
              {"objects", objects}};
}

// Field access that names the field path in every error.
const json& field(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument("scene spec: " + where + " is not an object");
  auto it = j.find(key);
  if (it == j.end())
    throw std::invalid_argument("scene spec: missing field '" + where + "." + key + "'");
  return *it;
}

template <typename T>
T get(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  try {
    return v.get<T>();
  } catch (const json::exception& e) {
    throw std::invalid_argument("scene spec: field '" + where + "." + key +
                                "' has the wrong type (" + v.type_name() + "): " + e.what());
  }
}

template <size_t N>
std::array<double, N> getArray(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_array() || v.size() != N)
    throw std::invalid_argument("scene spec: field '" + where + "." + key +
                                "' must be an array of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) {
    if (!v[i].is_number())
      throw std::invalid_argument("scene spec: field '" + where + "." + key + "[" +
                                  std::to_string(i) + "]' is not a number");
    out[i] = v[i].get<double>();
  }
  return out;
}

}  // namespace

double ObjectSpec::footprintRadius() const {
  if (size.empty()) return 0.0;
  if (shape == "cube" || shape == "pad") return size[0] * std::sqrt(2.0);
  if (shape == "bowl") return (size[0] + 0.01) * std::sqrt(2.0);
  return size[0];  // cylinder, sphere, plate
}

double ObjectSpec::restHeight() const {
  if (size.empty()) return 0.0;
  if (shape == "cube" || shape == "sphere") return size[0];
  if (shape == "bowl") return 0.0;  // body origin at the tray's floor bottom
  return size[1];                   // cylinder, plate, pad: half height
}

double ObjectSpec::topOffset() const {
  if (shape == "bowl") return size.size() > 1 ? size[1] : 0.0;
  return restHeight();
}

bool ObjectSpec::graspable() const {
  return shape == "cube" || shape == "cylinder" || shape == "sphere";
}

const ObjectSpec& SceneSpec::object(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return o;
  throw std::out_of_range("scene spec: no object named '" + name + "'");
}

ObjectSpec& SceneSpec::object(const std::string& name) {
  return const_cast<ObjectSpec&>(static_cast<const SceneSpec&>(*this).object(name));
}

bool SceneSpec::hasObject(const std::string& name) const {
  return std::any_of(objects.begin(), objects.end(),
                     [&](const ObjectSpec& o) { return o.name == name; });
}

void SceneSpec::validate() const {
  std::set<std::string> names;
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& o = objects[i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (o.name.empty()) throw std::invalid_argument("scene spec: " + where + ".name is empty");
    for (char c : o.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
        throw std::invalid_argument("scene spec: " + where + ".name '" + o.name +
                                    "' may only hold letters, digits and '_'");
    if (!names.insert(o.name).second)
      throw std::invalid_argument("scene spec: object name '" + o.name + "' repeats");
    const size_t n = expectedSizeCount(o.shape);
    if (n == 0)
      throw std::invalid_argument("scene spec: " + where + ".shape '" + o.shape +
                                  "' is not one of cube, cylinder, sphere, bowl, plate, pad");
    if (o.size.size() != n)
      throw std::invalid_argument("scene spec: " + where + ".size of a " + o.shape + " needs " +
                                  std::to_string(n) + " values, got " +
                                  std::to_string(o.size.size()));
    for (double v : o.size)
      if (!(v > 0.0 && v < 1.0))
        throw std::invalid_argument("scene spec: " + where + ".size values must be in (0, 1) m");
    for (double v : o.rgba)
      if (!(v >= 0.0 && v <= 1.0))
        throw std::invalid_argument("scene spec: " + where + ".rgba values must be in [0, 1]");
    double qn = 0;
    for (double v : o.quat) qn += v * v;
    if (!(qn > 1e-6)) throw std::invalid_argument("scene spec: " + where + ".quat is zero");
  }
  if (!key_object.empty() && !names.count(key_object))
    throw std::invalid_argument("scene spec: key_object '" + key_object + "' is not an object");
  if (!reference_object.empty() && !names.count(reference_object))
    throw std::invalid_argument("scene spec: reference_object '" + reference_object +
                                "' is not an object");
}

std::string SceneSpec::hash() const {
  const std::string text = specToJson(*this).dump();
  // The legacy basis: recorded bags carry these hashes (checksum.h).
  return hex64(fnv1a64(text, kFnv1a64LegacyBasis));
}

std::string SceneSpec::toJson() const {
  json j = specToJson(*this);
  j["hash"] = hash();
  return j.dump();
}

SceneSpec SceneSpec::fromJson(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("scene spec: not valid JSON: ") + e.what());
  }
  SceneSpec s;
  s.generator_version = get<int>(j, "generator_version", "spec");
  if (s.generator_version != kGeneratorVersion)
    throw std::invalid_argument(
        "scene spec: generator_version " + std::to_string(s.generator_version) +
        " is not supported (this is " + std::to_string(kGeneratorVersion) + ")");
  s.task = get<std::string>(j, "task", "spec");
  s.seed = get<uint64_t>(j, "seed", "spec");
  s.instruction = get<std::string>(j, "instruction", "spec");
  s.key_object = get<std::string>(j, "key_object", "spec");
  s.reference_object = get<std::string>(j, "reference_object", "spec");
  s.relation = get<std::string>(j, "relation", "spec");
  s.gripper_start = getArray<3>(j, "gripper_start", "spec");
  const json& objects = field(j, "objects", "spec");
  if (!objects.is_array())
    throw std::invalid_argument("scene spec: field 'spec.objects' must be an array");
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "]";
    const json& jo = objects[i];
    ObjectSpec o;
    o.name = get<std::string>(jo, "name", where);
    o.shape = get<std::string>(jo, "shape", where);
    o.color = get<std::string>(jo, "color", where);
    o.rgba = getArray<4>(jo, "rgba", where);
    o.size = get<std::vector<double>>(jo, "size", where);
    o.pos = getArray<3>(jo, "pos", where);
    o.quat = getArray<4>(jo, "quat", where);
    s.objects.push_back(o);
  }
  s.validate();
  if (j.contains("hash")) {
    const std::string stated = get<std::string>(j, "hash", "spec");
    if (stated != s.hash())
      throw std::invalid_argument("scene spec: hash " + stated + " does not match the content (" +
                                  s.hash() + "): the spec was edited without updating it");
  }
  return s;
}

SceneSpec loadSceneSpecFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open scene spec file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return SceneSpec::fromJson(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace sim
}  // namespace ftncfm
