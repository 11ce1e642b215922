#include "ftncfm_sim/gl_context.h"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

namespace ftncfm {
namespace sim {

namespace {

// The GL library is loaded at run time (RTLD_GLOBAL), never linked: MuJoCo's GL loader takes the
// first GetProcAddress it finds in the process, so only the chosen back-end may be present, and
// a process uses one back-end for its lifetime.
std::mutex library_mutex;
std::string loaded_backend;
void* library_handle = nullptr;

void* loadLibrary(const std::string& backend) {
  std::lock_guard<std::mutex> lock(library_mutex);
  if (!loaded_backend.empty()) {
    if (loaded_backend != backend)
      throw std::runtime_error("GL back-end " + backend +
                               " requested, but this process already uses " + loaded_backend +
                               " (one back-end per process)");
    return library_handle;
  }
  const std::vector<const char*> names =
      backend == "egl"
          ? std::vector<const char*>{"libEGL.so.1", "libEGL.so"}
          : std::vector<const char*>{"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};
  for (const char* n : names) {
    library_handle = dlopen(n, RTLD_NOW | RTLD_GLOBAL);
    if (library_handle) break;
  }
  if (!library_handle) throw std::runtime_error(backend + ": cannot load " + names.front());
  loaded_backend = backend;
  return library_handle;
}

// After a failed "auto" EGL attempt: unload it so OSMesa can be the process's back-end.
void unloadLibrary() {
  std::lock_guard<std::mutex> lock(library_mutex);
  if (library_handle) dlclose(library_handle);
  library_handle = nullptr;
  loaded_backend.clear();
}

template <typename F>
F symbol(void* library, const char* name) {
  F f = reinterpret_cast<F>(dlsym(library, name));
  if (!f) throw std::runtime_error(std::string("GL library lacks ") + name);
  return f;
}

// The EGL and OSMesa entry points used here, resolved from the loaded library.
struct EglApi {
  explicit EglApi(void* l)
      : GetProcAddress(symbol<PFNEGLGETPROCADDRESSPROC>(l, "eglGetProcAddress")),
        Initialize(symbol<PFNEGLINITIALIZEPROC>(l, "eglInitialize")),
        ChooseConfig(symbol<PFNEGLCHOOSECONFIGPROC>(l, "eglChooseConfig")),
        BindAPI(symbol<PFNEGLBINDAPIPROC>(l, "eglBindAPI")),
        CreateContext(symbol<PFNEGLCREATECONTEXTPROC>(l, "eglCreateContext")),
        DestroyContext(symbol<PFNEGLDESTROYCONTEXTPROC>(l, "eglDestroyContext")),
        MakeCurrent(symbol<PFNEGLMAKECURRENTPROC>(l, "eglMakeCurrent")),
        GetCurrentContext(symbol<PFNEGLGETCURRENTCONTEXTPROC>(l, "eglGetCurrentContext")),
        GetError(symbol<PFNEGLGETERRORPROC>(l, "eglGetError")) {}
  PFNEGLGETPROCADDRESSPROC GetProcAddress;
  PFNEGLINITIALIZEPROC Initialize;
  PFNEGLCHOOSECONFIGPROC ChooseConfig;
  PFNEGLBINDAPIPROC BindAPI;
  PFNEGLCREATECONTEXTPROC CreateContext;
  PFNEGLDESTROYCONTEXTPROC DestroyContext;
  PFNEGLMAKECURRENTPROC MakeCurrent;
  PFNEGLGETCURRENTCONTEXTPROC GetCurrentContext;
  PFNEGLGETERRORPROC GetError;
};

struct OsMesaApi {
  explicit OsMesaApi(void* l)
      : CreateContextExt(symbol<decltype(&OSMesaCreateContextExt)>(l, "OSMesaCreateContextExt")),
        DestroyContext(symbol<decltype(&OSMesaDestroyContext)>(l, "OSMesaDestroyContext")),
        MakeCurrent(symbol<decltype(&OSMesaMakeCurrent)>(l, "OSMesaMakeCurrent")),
        GetCurrentContext(
            symbol<decltype(&OSMesaGetCurrentContext)>(l, "OSMesaGetCurrentContext")) {}
  decltype(&OSMesaCreateContextExt) CreateContextExt;
  decltype(&OSMesaDestroyContext) DestroyContext;
  decltype(&OSMesaMakeCurrent) MakeCurrent;
  decltype(&OSMesaGetCurrentContext) GetCurrentContext;
};

class EglContext : public GlContext {
 public:
  EglContext() : egl_(loadLibrary("egl")) {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        egl_.GetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) throw std::runtime_error("EGL: no eglGetPlatformDisplayEXT");
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw std::runtime_error("EGL: no surfaceless Mesa display");
    EGLint major = 0, minor = 0;
    if (!egl_.Initialize(display_, &major, &minor))
      throw std::runtime_error("EGL: eglInitialize failed (error " + hexError() + ")");
    const EGLint attribs[] = {EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_ALPHA_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!egl_.ChooseConfig(display_, attribs, &config, 1, &n) || n < 1)
      throw std::runtime_error("EGL: no config with PBUFFER and OPENGL bits");
    if (!egl_.BindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: eglBindAPI(OpenGL) failed");
    context_ = egl_.CreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT)
      throw std::runtime_error("EGL: eglCreateContext failed (error " + hexError() + ")");
    makeCurrent();
  }
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl_.DestroyContext(display_, context_);
    }
    // The display is shared by every context of the process; eglTerminate would kill the others.
  }
  void makeCurrent() override {
    if (egl_.GetCurrentContext() == context_) return;
    if (!egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error("EGL: eglMakeCurrent failed (error " + hexError() + ")");
  }
  std::string backend() const override { return "egl"; }

 private:
  std::string hexError() const {
    char buf[16];
    snprintf(buf, sizeof(buf), "0x%04x", egl_.GetError());
    return buf;
  }
  EglApi egl_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

class OsMesaContext : public GlContext {
 public:
  OsMesaContext(int width, int height)
      : osmesa_(loadLibrary("osmesa")),
        width_(width),
        height_(height),
        buffer_(static_cast<size_t>(width) * height * 4) {
    context_ = osmesa_.CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!context_) throw std::runtime_error("OSMesa: OSMesaCreateContextExt failed");
    makeCurrent();
  }
  ~OsMesaContext() override {
    if (context_) osmesa_.DestroyContext(context_);
  }
  void makeCurrent() override {
    if (osmesa_.GetCurrentContext() == context_) return;
    if (!osmesa_.MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
  }
  std::string backend() const override { return "osmesa"; }

 private:
  OsMesaApi osmesa_;
  int width_, height_;
  std::vector<unsigned char> buffer_;
  OSMesaContext context_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> GlContext::create(const std::string& backend, int width, int height) {
  std::string choice = backend;
  if (choice == "auto") {
    const char* env = std::getenv("FTNCFM_GL_BACKEND");
    if (env && *env) choice = env;
  }
  if (choice == "egl") return std::make_unique<EglContext>();
  if (choice == "osmesa") return std::make_unique<OsMesaContext>(width, height);
  if (choice != "auto")
    throw std::invalid_argument("GL backend '" + choice + "' is not one of auto, egl, osmesa");
  try {
    return std::make_unique<EglContext>();
  } catch (const std::exception& egl_error) {
    unloadLibrary();
    try {
      return std::make_unique<OsMesaContext>(width, height);
    } catch (const std::exception& osmesa_error) {
      throw std::runtime_error(std::string("no headless GL context: ") + egl_error.what() + "; " +
                               osmesa_error.what());
    }
  }
}

}  // namespace sim
}  // namespace ftncfm
