// The OSMesa backend of GlContext (Mesa <= 25.0), loaded at run time with dlopen: a machine
// whose Mesa no longer ships libOSMesa still builds and runs softplan (on the EGL backend). See
// docs/rendering.md for the measured pitfalls this code avoids.

#include "osmesa_context.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "gl_api.hpp"
#include "gl_backends.hpp"

namespace softplan::render::detail {
namespace {

// The part of <GL/osmesa.h> used here (its values are Mesa's ABI), so that building needs no
// OSMesa header either.
struct OsMesaContextTag;
using OSMesaContext = OsMesaContextTag*;
constexpr int kOsMesaFormat = 0x22;
constexpr int kOsMesaDepthBits = 0x30;
constexpr int kOsMesaStencilBits = 0x31;
constexpr int kOsMesaAccumBits = 0x32;
constexpr int kOsMesaProfile = 0x33;
constexpr int kOsMesaCoreProfile = 0x34;
constexpr int kOsMesaMajorVersion = 0x36;
constexpr int kOsMesaMinorVersion = 0x37;
constexpr int kOsMesaYUp = 0x11;

struct OsMesaLibrary {
  void* handle = nullptr;
  OSMesaContext (*create)(const int* attributes, OSMesaContext share) = nullptr;
  unsigned char (*make_current)(OSMesaContext, void* buffer, unsigned type, int width,
                                int height) = nullptr;
  void (*pixel_store)(int name, int value) = nullptr;
  void (*destroy)(OSMesaContext) = nullptr;
  void* (*get_proc)(const char* name) = nullptr;
};

// libOSMesa, once per process (never closed: Mesa keeps global state that outlives contexts).
const OsMesaLibrary* library(std::string& error) {
  static const OsMesaLibrary loaded = [] {
    OsMesaLibrary lib;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
      lib.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (lib.handle != nullptr) break;
    }
    if (lib.handle == nullptr) return lib;
    const auto symbol = [&](auto& out, const char* name) {
      out = reinterpret_cast<std::remove_reference_t<decltype(out)>>(dlsym(lib.handle, name));
    };
    symbol(lib.create, "OSMesaCreateContextAttribs");
    symbol(lib.make_current, "OSMesaMakeCurrent");
    symbol(lib.pixel_store, "OSMesaPixelStore");
    symbol(lib.destroy, "OSMesaDestroyContext");
    symbol(lib.get_proc, "OSMesaGetProcAddress");
    return lib;
  }();
  if (loaded.handle == nullptr) {
    error =
        "libOSMesa is not installed (Debian 12: apt-get install libosmesa6; Mesa 25.1 and "
        "later no longer ship it: use --gl egl)";
    return nullptr;
  }
  if (loaded.create == nullptr || loaded.make_current == nullptr || loaded.pixel_store == nullptr ||
      loaded.destroy == nullptr || loaded.get_proc == nullptr) {
    error = "libOSMesa lacks OSMesaCreateContextAttribs or another entry point it needs";
    return nullptr;
  }
  return &loaded;
}

constexpr unsigned kUnsignedByte = 0x1401;  // GL_UNSIGNED_BYTE

class OsMesaGlContext final : public GlContext {
 public:
  OsMesaGlContext(const OsMesaLibrary& lib, OSMesaContext context, int width, int height)
      : lib_(lib),
        context_(context),
        width_(width),
        height_(height),
        pixels_(static_cast<std::size_t>(width) * height * 4) {}
  ~OsMesaGlContext() override {
    release();
    lib_.destroy(context_);
  }

  bool load(std::string& missing) { return load_gl_api(api_, lib_.get_proc, missing); }

  bool make_current() override {
    if (lib_.make_current(context_, pixels_.data(), kUnsignedByte, width_, height_) == 0)
      return false;
    // Row 0 of the buffer is the top of the picture (the Image convention). Must follow
    // MakeCurrent, which resets it.
    lib_.pixel_store(kOsMesaYUp, 0);
    set_current_gl_api(&api_);
    return true;
  }
  bool resize(int width, int height) override {
    if (!size_in_range(width, height)) return false;
    // The new buffer is bound before the old one is freed: a refused MakeCurrent leaves the
    // context on its old buffer and size, never on freed memory.
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 4, 0);
    if (lib_.make_current(context_, pixels.data(), kUnsignedByte, width, height) == 0) {
      make_current();
      return false;
    }
    pixels_.swap(pixels);
    width_ = width;
    height_ = height;
    return make_current();
  }
  void release() override {
    if (current_gl_api() != &api_) return;  // another context is current: leave it be
    lib_.make_current(nullptr, nullptr, 0, 0, 0);
    set_current_gl_api(nullptr);
  }
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }
  std::span<const std::uint8_t> finish() override {
    // OSMesa writes the buffer only when the commands are flushed.
    api_.glFinish();
    return pixels_;
  }
  [[nodiscard]] std::string description() const override {
    return "OSMesa: " + renderer_description(api_);
  }

 private:
  const OsMesaLibrary& lib_;
  OSMesaContext context_;
  GlApi api_;
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace

Result<std::unique_ptr<GlContext>> create_osmesa_context(int width, int height) {
  std::string error;
  const OsMesaLibrary* lib = library(error);
  if (lib == nullptr) return context_error(error);
  // Without OSMESA_DEPTH_BITS there is no depth buffer and depth testing silently does nothing.
  const int attributes[] = {kOsMesaFormat,
                            0x1908 /* GL_RGBA */,
                            kOsMesaDepthBits,
                            24,
                            kOsMesaStencilBits,
                            8,
                            kOsMesaAccumBits,
                            0,
                            kOsMesaProfile,
                            kOsMesaCoreProfile,
                            kOsMesaMajorVersion,
                            3,
                            kOsMesaMinorVersion,
                            3,
                            0};
  OSMesaContext raw = lib->create(attributes, nullptr);
  if (raw == nullptr) {
    return context_error(
        "OSMesa could not create an OpenGL 3.3 core-profile context (is libosmesa6 installed, "
        "and is this Mesa older than 25.1?)");
  }
  auto context = std::make_unique<OsMesaGlContext>(*lib, raw, width, height);
  std::string missing;
  if (!context->load(missing)) return context_error("OSMesa does not provide " + missing);
  if (!context->make_current()) {
    return context_error("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                         std::to_string(height) + " RGBA buffer");
  }
  if (gl().glGetString(GL_VERSION) == nullptr)
    return context_error("the OSMesa context is current but glGetString(GL_VERSION) is NULL");
  return Result<std::unique_ptr<GlContext>>(std::move(context));
}

}  // namespace softplan::render::detail

// LeakSanitizer reads this hook at start-up (it is inert without -fsanitize=address). Mesa's
// OSMesaMakeCurrent allocates a framebuffer per colour/depth format that OSMesaDestroyContext
// never frees (~0.5 KB, once per format and size); that is Mesa's, not ours, so leaks whose
// allocation happened inside libOSMesa are not reported. Leaks in our code still are.
extern "C" const char* __lsan_default_suppressions();  // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
