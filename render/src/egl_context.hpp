#pragma once
// The surfaceless EGL GlContext behind create_offscreen_context (gl_context.hpp).

#include <memory>

#include "softplan/base/result.hpp"
#include "softplan/render/gl_context.hpp"

namespace softplan::render::detail {

// A context of the size (already checked by the caller), current on the calling thread.
Result<std::unique_ptr<GlContext>> create_egl_context(int width, int height);

}  // namespace softplan::render::detail
