// The plane's irradiance, tone mapped for the sRGB swapchain: the caustic texture inside its
// extent, the direct light alone outside it (the shadow always lies inside). Exposure is a
// linear scale; the highlight roll-off is extended Reinhard on luminance,
// L' = L (1 + L / W²) / (1 + L), which keeps each pixel's chromaticity (as src/io/image.h).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(set = 0, binding = VIEW_BINDING_PLANE) uniform sampler2D plane_image;

layout(location = 0) in vec2 v_ab;
layout(location = 0) out vec4 out_colour;

void main()
{
    vec2 st = (v_ab - fr.extent.xy) / (fr.extent.zw - fr.extent.xy);
    bool inside = fr.quad.w > 0.5 && all(greaterThanEqual(st, vec2(0.0))) &&
                  all(lessThanEqual(st, vec2(1.0)));
    vec3 e = inside ? texture(plane_image, st).rgb : fr.direct.rgb;
    vec3 c = max(e, vec3(0.0)) * fr.eye.w;
    float l = dot(c, vec3(0.2126, 0.7152, 0.0722)); // Rec. 709 luminance
    float w = fr.direct.w;
    float rolled = w > 0.0 ? l * (1.0 + l / (w * w)) / (1.0 + l) : l; // w = 0: none
    out_colour = vec4(l > 0.0 ? c * (rolled / l) : vec3(0.0), 1.0);
}
