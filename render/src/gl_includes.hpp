#pragma once
// The one place GL headers come in (core profile 3.3 entry points, exported by libOSMesa itself;
// GL_GLEXT_PROTOTYPES is set by render/CMakeLists.txt).

#include <GL/gl.h>
#include <GL/glext.h>
