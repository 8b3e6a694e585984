// The GL function table (gl_api.hpp).

#include "gl_api.hpp"

#include <cassert>

namespace softplan::render::detail {
namespace {

// The table of the context current on this thread: a GL context is current per thread, so its
// entry points are too.
thread_local const GlApi* t_current = nullptr;

}  // namespace

bool load_gl_api(GlApi& api, GlProcLookup lookup, std::string& missing) {
#define SOFTPLAN_GL_LOAD(name)                                    \
  api.name = reinterpret_cast<decltype(api.name)>(lookup(#name)); \
  if (api.name == nullptr) {                                      \
    missing = #name;                                              \
    return false;                                                 \
  }
  SOFTPLAN_GL_FUNCTIONS(SOFTPLAN_GL_LOAD)
#undef SOFTPLAN_GL_LOAD
  return true;
}

const GlApi& gl() {
  assert(t_current != nullptr && "a GL call with no current softplan context");
  return *t_current;
}

void set_current_gl_api(const GlApi* api) { t_current = api; }

const GlApi* current_gl_api() { return t_current; }

}  // namespace softplan::render::detail
