#pragma once
// GlContext: an offscreen OpenGL 3.3 core-profile context that renders into a CPU-side RGBA
// image. The renderer talks to GL only through whatever context is current, so the backend can be
// swapped: OSMesa (Debian 12, Mesa 22) or an EGL surfaceless context, the path that remains where
// Mesa ≥ 25.1 no longer ships OSMesa (GlBackend). No GL header is needed to use this interface.
//
// One context per process: llvmpipe serialises every context behind one rasterizer lock, so more
// buy nothing. The caller owns the context (there is no global one) and must keep it alive longer
// than every Renderer made with it. A context is bound to the thread that called make_current().

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "scene/enum_table.hpp"
#include "softplan/base/result.hpp"

namespace softplan::render {

class GlContext {
 public:
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  virtual ~GlContext() = default;

  // Binds the context (and its colour + 24-bit depth buffer) to the calling thread.
  virtual bool make_current() = 0;
  // Unbinds it from the calling thread, so another thread may make it current.
  virtual void release() = 0;

  // Changes the framebuffer size (pixels in [1, 16384]) and makes the context current; GL objects
  // survive. False if the size is out of range or the backend refuses.
  virtual bool resize(int width, int height) = 0;

  [[nodiscard]] virtual int width() const = 0;
  [[nodiscard]] virtual int height() const = 0;

  // Waits for all GL work and returns the framebuffer: height rows of width RGBA8 pixels, the TOP
  // row first. Valid until the next GL call on this context.
  virtual std::span<const std::uint8_t> finish() = 0;

  // "OSMesa: llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6", or "EGL: ...".
  [[nodiscard]] virtual std::string description() const = 0;
};

// Which implementation makes the context. Both are Mesa's llvmpipe on a machine without a GPU and
// give the same pixels (tests/render/gl_backend_test.cpp):
//   osmesa  libOSMesa (Debian 12's Mesa 22; Mesa 25.1 and later no longer ship it), loaded at run
//           time, so that softplan builds and runs where it is missing;
//   egl     a surfaceless EGL display (EGL_MESA_platform_surfaceless) drawing into a framebuffer
//           object; the path for newer Mesa, and for a GPU's driver where there is one;
//   auto    osmesa when it loads, else egl (the first error is kept for the message).
enum class GlBackend { kAuto, kOsMesa, kEgl };
inline constexpr EnumName<GlBackend> kGlBackendNames[] = {
    {"auto", GlBackend::kAuto}, {"osmesa", GlBackend::kOsMesa}, {"egl", GlBackend::kEgl}};
inline constexpr EnumTable<GlBackend> kGlBackends{kGlBackendNames};

// An offscreen context of the given size in pixels, already current on the calling thread. Also
// raises glibc's heap trim threshold (mallopt), because llvmpipe allocates and frees its large
// per-frame buffers and trimming them back to the kernel every frame makes it 2–6× slower
// (docs/rendering.md). Fails with a message (never crashes) when no context can be made; sizes
// must be in [1, 16384].
Result<std::unique_ptr<GlContext>> create_offscreen_context(int width, int height,
                                                            GlBackend backend = GlBackend::kAuto);

}  // namespace softplan::render
