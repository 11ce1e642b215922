#include "ftncfm_sim/renderer.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace ftncfm {
namespace sim {

CameraIntrinsics cameraIntrinsics(double fovy_degrees, int width, int height) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  // MuJoCo's fovy is the vertical field of view; pixels are square.
  k.fy = 0.5 * height / std::tan(0.5 * fovy_degrees * M_PI / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

Renderer::Renderer(const mjModel* model, const std::string& camera, const RenderOptions& options)
    : options_(options), camera_name_(camera) {
  if (options.width <= 0 || options.height <= 0)
    throw std::invalid_argument("render size must be positive");
  gl_ = GlContext::create(options.backend, options.width, options.height);
  buffer_.resize(static_cast<size_t>(options.width) * options.height * 3);
  setModel(model);
}

void Renderer::freeScene() {
  if (!has_scene_) return;
  gl_->makeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  has_scene_ = false;
}

void Renderer::setModel(const mjModel* model) {
  if (model->vis.global.offwidth < options_.width || model->vis.global.offheight < options_.height)
    throw std::invalid_argument("model offscreen buffer is smaller than the render size");
  freeScene();
  gl_->makeCurrent();
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  const int cam = mj_name2id(model, mjOBJ_CAMERA, camera_name_.c_str());
  if (cam < 0) throw std::invalid_argument("model has no camera '" + camera_name_ + "'");
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = cam;
  mjv_makeScene(model, &scene_, 200);
  mjr_makeContext(model, &context_, mjFONTSCALE_100);
  has_scene_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("offscreen framebuffer not available (" + gl_->backend() + ")");
}

Renderer::~Renderer() {
  // A renderer destroyed on another thread than the one that last rendered (a node's service
  // thread, at shutdown) cannot make an EGL context current that is still current there: free the
  // CPU-side scene and leave the GL objects to the context's own destruction; never throw here.
  try {
    freeScene();
  } catch (const std::exception&) {
    mjv_freeScene(&scene_);
    has_scene_ = false;
  }
}

Image Renderer::render(const mjModel* model, mjData* data) {
  gl_->makeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjv_updateScene(model, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, options_.width, options_.height};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(buffer_.data(), nullptr, viewport, &context_);
  Image image;
  image.width = options_.width;
  image.height = options_.height;
  image.rgb.resize(buffer_.size());
  // readPixels rows run bottom-up; Image rows run top-down.
  const size_t row = static_cast<size_t>(options_.width) * 3;
  for (int y = 0; y < options_.height; ++y)
    std::memcpy(&image.rgb[y * row], &buffer_[(options_.height - 1 - y) * row], row);
  return image;
}

}  // namespace sim
}  // namespace ftncfm
