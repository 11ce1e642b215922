// Offscreen rendering of a MuJoCo model from its fixed camera into an ftncfm::Image (RGB, top row
// first). Deterministic: the same state renders the same bytes.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "ftncfm_sim/gl_context.h"
#include "ftncfm_core/sample.h"

namespace ftncfm {
namespace sim {

struct RenderOptions {
  int width = 128;
  int height = 128;
  // "auto" (EGL, then OSMesa; FTNCFM_GL_BACKEND overrides), "egl", "osmesa", or "none" (no
  // rendering: observe() returns an empty image; for privileged-state policies and physics tests).
  std::string backend = "auto";
};

// Pinhole intrinsics of the camera at the render resolution (square pixels, centred).
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};
CameraIntrinsics cameraIntrinsics(double fovy_degrees, int width, int height);

class Renderer {
 public:
  // The model must have been built with an offscreen buffer of at least width x height.
  Renderer(const mjModel* model, const std::string& camera, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Re-targets the renderer at another model (a rebuilt scene), keeping the GL context.
  void setModel(const mjModel* model);
  Image render(const mjModel* model, mjData* data);
  std::string backend() const { return gl_->backend(); }

 private:
  void freeScene();
  RenderOptions options_;
  std::string camera_name_;
  std::unique_ptr<GlContext> gl_;
  bool has_scene_ = false;
  mjvScene scene_;
  mjrContext context_;
  mjvCamera camera_;
  mjvOption option_;
  std::vector<unsigned char> buffer_;
};

}  // namespace sim
}  // namespace ftncfm
