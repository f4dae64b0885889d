// The viewer's per-frame uniforms (src/view/view_layout.h).
#ifndef VIEW_COMMON_GLSL
#define VIEW_COMMON_GLSL

#include "view/view_layout.h"

layout(std140, set = 0, binding = VIEW_BINDING_FRAME) uniform Frame { view_frame fr; };

mat4 view_proj() { return mat4(fr.view_proj[0], fr.view_proj[1], fr.view_proj[2], fr.view_proj[3]); }

#endif
