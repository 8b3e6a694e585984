// Choosing the GlContext implementation (gl_context.hpp).

#include "softplan/render/gl_context.hpp"

#include <malloc.h>

#include "egl_context.hpp"
#include "gl_backends.hpp"
#include "osmesa_context.hpp"

namespace softplan::render {
namespace detail {}  // namespace detail

Result<std::unique_ptr<GlContext>> create_offscreen_context(int width, int height,
                                                            GlBackend backend) {
  if (!detail::size_in_range(width, height)) {
    return detail::context_error("image size " + std::to_string(width) + "x" +
                                 std::to_string(height) + " is outside [1, " +
                                 std::to_string(detail::kMaxContextSize) + "]");
  }
  // llvmpipe mallocs and frees multi-megabyte buffers every frame; with glibc's default trim
  // threshold each free hands the pages back to the kernel and the next frame faults them in
  // again (measured 2–6× slower). Keep up to 512 MiB of free heap, grow the heap 64 MiB at a time.
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  switch (backend) {
    case GlBackend::kOsMesa:
      return detail::create_osmesa_context(width, height);
    case GlBackend::kEgl:
      return detail::create_egl_context(width, height);
    case GlBackend::kAuto:
      break;
  }
  Result<std::unique_ptr<GlContext>> osmesa = detail::create_osmesa_context(width, height);
  if (osmesa.ok()) return osmesa;
  Result<std::unique_ptr<GlContext>> egl = detail::create_egl_context(width, height);
  if (egl.ok()) return egl;
  return detail::context_error(
      "no OpenGL context: OSMesa: " + osmesa.diagnostics().front().message +
      "; EGL: " + egl.diagnostics().front().message);
}

}  // namespace softplan::render
