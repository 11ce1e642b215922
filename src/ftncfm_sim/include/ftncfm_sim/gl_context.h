// A headless OpenGL context for MuJoCo's offscreen renderer: EGL on Mesa's surfaceless platform,
// or OSMesa as the fallback. MuJoCo creates no context itself.
#pragma once

#include <memory>
#include <string>

namespace ftncfm {
namespace sim {

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;
  virtual std::string backend() const = 0;  // "egl" or "osmesa"

  // backend: "egl", "osmesa", or "auto" (EGL, then OSMesa). The environment variable
  // FTNCFM_GL_BACKEND, when set, overrides "auto". Throws std::runtime_error naming what failed.
  static std::unique_ptr<GlContext> create(const std::string& backend, int width, int height);
};

}  // namespace sim
}  // namespace ftncfm
