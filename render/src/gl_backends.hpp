#pragma once
// What the GlContext implementations behind create_offscreen_context (gl_context.hpp) share:
// the size limit, the error they report, the renderer string (osmesa_context.hpp,
// egl_context.hpp make the contexts).

#include <memory>
#include <string>

#include "gl_api.hpp"
#include "softplan/render/gl_context.hpp"

namespace softplan::render::detail {

inline constexpr int kMaxContextSize = 16384;  // llvmpipe's largest framebuffer

[[nodiscard]] inline bool size_in_range(int width, int height) {
  return width >= 1 && height >= 1 && width <= kMaxContextSize && height <= kMaxContextSize;
}

inline Diagnostic context_error(std::string message) {
  return make_error(SourceLocation{"<gl>", 0, 0}, "", std::move(message));
}

// "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6" of the current context.
std::string renderer_description(const GlApi& api);

}  // namespace softplan::render::detail
