// The OSMesa backend of GlContext (Mesa ≤ 25.0). See docs/rendering.md for the measured pitfalls
// this code avoids.

#include <GL/osmesa.h>
#include <malloc.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gl_includes.hpp"
#include "softplan/render/gl_context.hpp"

namespace softplan::render {
namespace {

constexpr int kMaxSize = 16384;  // llvmpipe's largest framebuffer; the scene format's limit

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(OSMesaContext context, int width, int height)
      : context_(context),
        width_(width),
        height_(height),
        pixels_(static_cast<std::size_t>(width) * height * 4) {}
  ~OsMesaContext() override {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }

  bool make_current() override {
    if (OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, width_, height_) == 0) {
      return false;
    }
    // Row 0 of the buffer is the top of the picture (the Image convention). Must follow
    // MakeCurrent, which resets it.
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    return true;
  }
  bool resize(int width, int height) override {
    if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize) return false;
    width_ = width;
    height_ = height;
    pixels_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    return make_current();
  }
  void release() override { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }
  std::span<const std::uint8_t> finish() override {
    // OSMesa writes the buffer only when the commands are flushed.
    glFinish();
    return pixels_;
  }
  [[nodiscard]] std::string description() const override {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string("OSMesa: ") + (renderer != nullptr ? renderer : "?") + ", " +
           (version != nullptr ? version : "?");
  }

 private:
  OSMesaContext context_;
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;
};

Diagnostic context_error(std::string message) {
  return make_error(SourceLocation{"<gl>", 0, 0}, "", std::move(message));
}

}  // namespace

Result<std::unique_ptr<GlContext>> create_offscreen_context(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize) {
    return context_error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is outside [1, 8192]");
  }
  // llvmpipe mallocs and frees multi-megabyte buffers every frame; with glibc's default trim
  // threshold each free hands the pages back to the kernel and the next frame faults them in
  // again (measured 2–6× slower). Keep up to 512 MiB of free heap, grow the heap 64 MiB at a time.
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);

  // Without OSMESA_DEPTH_BITS there is no depth buffer and depth testing silently does nothing.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext raw = OSMesaCreateContextAttribs(attributes, nullptr);
  if (raw == nullptr) {
    return context_error(
        "OSMesa could not create an OpenGL 3.3 core-profile context (is libosmesa6 installed, "
        "and is this Mesa older than 25.1?)");
  }
  auto context = std::make_unique<OsMesaContext>(raw, width, height);
  if (!context->make_current()) {
    return context_error("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                         std::to_string(height) + " RGBA buffer");
  }
  const GLubyte* version = glGetString(GL_VERSION);
  if (version == nullptr) {
    // The symptom of libGL (GLVND) linked next to libOSMesa: every call goes to a dispatch table
    // with no current context.
    return context_error(
        "the OSMesa context is current but glGetString(GL_VERSION) is NULL: is libGL linked "
        "into this program next to libOSMesa?");
  }
  return Result<std::unique_ptr<GlContext>>(std::move(context));
}

}  // namespace softplan::render

// LeakSanitizer reads this hook at start-up (it is inert without -fsanitize=address). Mesa's
// OSMesaMakeCurrent allocates a framebuffer per colour/depth format that OSMesaDestroyContext
// never frees (~0.5 KB, once per format and size); that is Mesa's, not ours, so leaks whose
// allocation happened inside libOSMesa are not reported. Leaks in our code still are.
extern "C" const char* __lsan_default_suppressions();  // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
