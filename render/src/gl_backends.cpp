#include "gl_backends.hpp"

#include <string>

#include "gl_includes.hpp"

namespace softplan::render::detail {

std::string renderer_description(const GlApi& api) {
  const auto* renderer = reinterpret_cast<const char*>(api.glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(api.glGetString(GL_VERSION));
  return std::string(renderer != nullptr ? renderer : "?") + ", " +
         (version != nullptr ? version : "?");
}

}  // namespace softplan::render::detail
