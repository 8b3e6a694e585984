// The EGL backend of GlContext: a surfaceless EGL display (EGL_MESA_platform_surfaceless; Mesa's
// llvmpipe where there is no GPU) with an OpenGL 3.3 core context that draws into a framebuffer
// object of its own, read back with glReadPixels. The path that outlives OSMesa (Mesa >= 25.1).

#include "egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "gl_api.hpp"
#include "gl_backends.hpp"

namespace softplan::render::detail {
namespace {

void* egl_proc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string(what) + " failed (EGL error " + code + ")";
}

class EglGlContext final : public GlContext {
 public:
  EglGlContext(EGLDisplay display, EGLContext context) : display_(display), context_(context) {}
  ~EglGlContext() override {
    // Objects exist only once set_up loaded the entry points; a half-loaded table has nulls.
    if (loaded_ && make_current()) {
      if (framebuffer_ != 0) api_.glDeleteFramebuffers(1, &framebuffer_);
      if (colour_ != 0) api_.glDeleteRenderbuffers(1, &colour_);
      if (depth_ != 0) api_.glDeleteRenderbuffers(1, &depth_);
    }
    release();
    eglDestroyContext(display_, context_);
    // The display is left initialised: another context of this process may be using it.
  }

  // Loads the entry points and makes the framebuffer; "" or what failed.
  std::string set_up(int width, int height) {
    std::string missing;
    if (!load_gl_api(api_, egl_proc, missing)) return "EGL does not provide " + missing;
    loaded_ = true;
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_FALSE)
      return egl_error("eglMakeCurrent (surfaceless)");
    set_current_gl_api(&api_);
    api_.glGenFramebuffers(1, &framebuffer_);
    api_.glGenRenderbuffers(1, &colour_);
    api_.glGenRenderbuffers(1, &depth_);
    if (!resize(width, height)) return "the framebuffer object is incomplete";
    return "";
  }

  bool make_current() override {
    if (!loaded_ || eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_FALSE)
      return false;
    set_current_gl_api(&api_);
    api_.glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    return true;
  }
  bool resize(int width, int height) override {
    if (!size_in_range(width, height) || !make_current()) return false;
    width_ = width;
    height_ = height;
    api_.glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    api_.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    api_.glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    api_.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
    api_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    api_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                   depth_);
    pixels_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    return api_.glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  }
  void release() override {
    if (eglGetCurrentContext() != context_) return;  // another context is current: leave it be
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    set_current_gl_api(nullptr);
  }
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }
  std::span<const std::uint8_t> finish() override {
    api_.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    api_.glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
    // GL's row 0 is the bottom of the picture; the Image convention is the top row first.
    const std::size_t row = static_cast<std::size_t>(width_) * 4;
    std::vector<std::uint8_t> swap(row);
    for (int y = 0; y < height_ / 2; ++y) {
      std::uint8_t* a = pixels_.data() + static_cast<std::size_t>(y) * row;
      std::uint8_t* b = pixels_.data() + static_cast<std::size_t>(height_ - 1 - y) * row;
      std::memcpy(swap.data(), a, row);
      std::memcpy(a, b, row);
      std::memcpy(b, swap.data(), row);
    }
    return pixels_;
  }
  [[nodiscard]] std::string description() const override {
    return "EGL: " + renderer_description(api_);
  }

 private:
  EGLDisplay display_;
  EGLContext context_;
  GlApi api_;
  bool loaded_ = false;  // the entry points are all there
  GLuint framebuffer_ = 0;
  GLuint colour_ = 0;
  GLuint depth_ = 0;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

// The surfaceless display, initialised; EGL_NO_DISPLAY with `error` set when there is none.
EGLDisplay surfaceless_display(std::string& error) {
  const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (extensions == nullptr ||
      std::strstr(extensions, "EGL_MESA_platform_surfaceless") == nullptr) {
    error =
        "this EGL has no surfaceless platform (EGL_MESA_platform_surfaceless; Debian: "
        "apt-get install libegl-mesa0)";
    return EGL_NO_DISPLAY;
  }
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay display = get_display != nullptr ? get_display(EGL_PLATFORM_SURFACELESS_MESA,
                                                            EGL_DEFAULT_DISPLAY, nullptr)
                                              : EGL_NO_DISPLAY;
  EGLint major = 0;
  EGLint minor = 0;
  if (display == EGL_NO_DISPLAY || eglInitialize(display, &major, &minor) == EGL_FALSE) {
    error = egl_error("eglInitialize of the surfaceless display");
    return EGL_NO_DISPLAY;
  }
  return display;
}

}  // namespace

Result<std::unique_ptr<GlContext>> create_egl_context(int width, int height) {
  std::string error;
  const EGLDisplay display = surfaceless_display(error);
  if (display == EGL_NO_DISPLAY) return context_error(error);
  if (eglBindAPI(EGL_OPENGL_API) == EGL_FALSE)
    return context_error(egl_error("eglBindAPI(OpenGL)"));
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  // No config: the context draws only into its own framebuffer object (EGL_KHR_no_config_context).
  const EGLContext raw = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (raw == EGL_NO_CONTEXT)
    return context_error(egl_error("eglCreateContext (OpenGL 3.3 core, no config)"));
  auto context = std::make_unique<EglGlContext>(display, raw);
  if (const std::string failed = context->set_up(width, height); !failed.empty())
    return context_error(failed);
  return Result<std::unique_ptr<GlContext>>(std::move(context));
}

}  // namespace softplan::render::detail
