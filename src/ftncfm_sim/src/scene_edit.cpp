#include "ftncfm_sim/scene_edit.h"

#include <stdexcept>

#include "ftncfm_sim/object_catalog.h"

namespace ftncfm {
namespace sim {

SceneSpec scaleObject(const SceneSpec& spec, const std::string& name, double factor) {
  if (!(factor > 0)) throw std::invalid_argument("scaleObject: factor must be positive");
  SceneSpec out = spec;
  ObjectSpec& o = out.object(name);
  const double support = o.pos[2] - o.restHeight();
  for (double& s : o.size) s *= factor;
  o.pos[2] = support + o.restHeight();
  out.validate();
  return out;
}

SceneSpec recolorObject(const SceneSpec& spec, const std::string& name, const std::string& color) {
  SceneSpec out = spec;
  ObjectSpec& o = out.object(name);
  o.rgba = colorRgba(color);
  o.color = color;
  out.validate();
  return out;
}

SceneSpec moveObject(const SceneSpec& spec, const std::string& name, double x, double y) {
  SceneSpec out = spec;
  ObjectSpec& o = out.object(name);
  o.pos = {{x, y, o.restHeight()}};
  out.validate();
  return out;
}

SceneSpec substituteObject(const SceneSpec& spec, const std::string& name, const std::string& shape,
                           const std::string& color) {
  SceneSpec out = spec;
  ObjectSpec& o = out.object(name);
  if (o.shape == shape)
    throw std::invalid_argument("substituteObject: '" + name + "' already is a " + shape);
  const double support = o.pos[2] - o.restHeight();
  o.shape = shape;
  o.size = defaultSize(shape);
  if (!color.empty()) {
    o.color = color;
    o.rgba = colorRgba(color);
  }
  o.name = o.color + "_" + shapeNoun(shape);
  o.pos[2] = support + o.restHeight();
  if (o.name != name && spec.hasObject(o.name))
    throw std::invalid_argument("substituteObject: the scene already has a '" + o.name + "'");
  if (out.key_object == name) out.key_object = o.name;
  if (out.reference_object == name) out.reference_object = o.name;
  out.validate();
  return out;
}

}  // namespace sim
}  // namespace ftncfm
