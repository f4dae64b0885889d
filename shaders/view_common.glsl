// The viewer's per-frame uniforms (src/view/view_layout.h).
#ifndef VIEW_COMMON_GLSL
#define VIEW_COMMON_GLSL

#include "view/view_layout.h"

layout(std140, set = 0, binding = VIEW_BINDING_FRAME) uniform Frame { view_frame fr; };

mat4 view_proj() { return mat4(fr.view_proj[0], fr.view_proj[1], fr.view_proj[2], fr.view_proj[3]); }

// Irradiance e to display colour: exposure is a linear scale; the highlight roll-off is
// extended Reinhard on luminance, L' = L (1 + L / W²) / (1 + L), which keeps each pixel's
// chromaticity (as src/io/image.h).
vec3 view_tone_map(vec3 e)
{
    vec3 c = max(e, vec3(0.0)) * fr.eye.w;
    float l = dot(c, vec3(0.2126, 0.7152, 0.0722)); // Rec. 709 luminance
    float w = fr.direct.w;
    float rolled = w > 0.0 ? l * (1.0 + l / (w * w)) / (1.0 + l) : l; // w = 0: none
    return l > 0.0 ? c * (rolled / l) : vec3(0.0);
}

#endif
