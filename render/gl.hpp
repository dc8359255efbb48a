#pragma once
// The one place render/ includes OpenGL. Debian's libOSMesa exports the whole
// GL 4.5 core API itself, so prototypes link straight against it; no loader
// and no libGL (which, linked beside OSMesa, makes every GL call fail).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
// osmesa.h brings gl.h, which glext.h needs first: keep this order.
// clang-format off
#include <GL/osmesa.h>
#include <GL/glext.h>
// clang-format on
