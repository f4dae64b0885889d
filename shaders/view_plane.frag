// The plane's irradiance in the caustic's extent, tone mapped for the sRGB swapchain: the
// caustic texture (the direct light alone while there is no caustic image).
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
    out_colour = vec4(view_tone_map(e), 1.0);
}
