#pragma once
// The GL entry points the renderer uses, as a table of function pointers filled from the current
// backend's proc-address lookup (OSMesaGetProcAddress, eglGetProcAddress). Calls never go to a
// linked GL symbol: libOSMesa and GLVND's libOpenGL both export `glClear`, and a linked call
// would reach whichever the dynamic linker bound first, not the context in use. The headers give
// the prototypes (GL_GLEXT_PROTOTYPES), used only for the pointers' types.

#include <string>

#include "gl_includes.hpp"

namespace softplan::render::detail {

// X(name) for every function, one per line, sorted (clang-format would fold the list).
// clang-format off
#define SOFTPLAN_GL_FUNCTIONS(X) \
  X(glAttachShader) \
  X(glBindBuffer) \
  X(glBindFramebuffer) \
  X(glBindRenderbuffer) \
  X(glBindVertexArray) \
  X(glBlendFuncSeparate) \
  X(glBufferData) \
  X(glCheckFramebufferStatus) \
  X(glClear) \
  X(glClearColor) \
  X(glClearDepth) \
  X(glCompileShader) \
  X(glCreateProgram) \
  X(glCreateShader) \
  X(glDeleteBuffers) \
  X(glDeleteFramebuffers) \
  X(glDeleteProgram) \
  X(glDeleteRenderbuffers) \
  X(glDeleteShader) \
  X(glDeleteVertexArrays) \
  X(glDepthFunc) \
  X(glDepthMask) \
  X(glDisable) \
  X(glDrawArrays) \
  X(glDrawElements) \
  X(glEnable) \
  X(glEnableVertexAttribArray) \
  X(glFinish) \
  X(glFramebufferRenderbuffer) \
  X(glGenBuffers) \
  X(glGenFramebuffers) \
  X(glGenRenderbuffers) \
  X(glGenVertexArrays) \
  X(glGetError) \
  X(glGetFloatv) \
  X(glGetProgramInfoLog) \
  X(glGetProgramiv) \
  X(glGetShaderInfoLog) \
  X(glGetShaderiv) \
  X(glGetString) \
  X(glGetUniformLocation) \
  X(glLineWidth) \
  X(glLinkProgram) \
  X(glPixelStorei) \
  X(glPolygonOffset) \
  X(glReadPixels) \
  X(glRenderbufferStorage) \
  X(glShaderSource) \
  X(glUniform1f) \
  X(glUniform3f) \
  X(glUniform3fv) \
  X(glUniformMatrix4fv) \
  X(glUseProgram) \
  X(glVertexAttrib3f) \
  X(glVertexAttrib4f) \
  X(glVertexAttribPointer) \
  X(glViewport)
// clang-format on

struct GlApi {
// The name is both the declared function and the member; it cannot be parenthesised.
#define SOFTPLAN_GL_MEMBER(name) \
  decltype(&::name) name = nullptr;  // NOLINT(bugprone-macro-parentheses)
  SOFTPLAN_GL_FUNCTIONS(SOFTPLAN_GL_MEMBER)
#undef SOFTPLAN_GL_MEMBER
};

using GlProcLookup = void* (*)(const char* name);

// Fills `api` from `lookup`; false with `missing` naming the first entry point it lacks.
bool load_gl_api(GlApi& api, GlProcLookup lookup, std::string& missing);

// The table of the context current on this thread (set by the contexts' make_current and
// cleared by release); calling through it with no current context is a bug (asserted).
const GlApi& gl();
void set_current_gl_api(const GlApi* api);
// The table current on this thread, or null: a context releases only if it is its own.
const GlApi* current_gl_api();

}  // namespace softplan::render::detail
