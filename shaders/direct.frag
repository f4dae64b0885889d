// Direct light on the plane: E |cos θ| times the light's colour (pc.direct), except inside the
// casters' shadow, the convex counter-clockwise polygon in the shadow buffer (DESIGN §2).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(location = 0) out vec4 out_colour;

bool in_shadow(vec2 x)
{
    uint n = pc.shadow_count;
    if (n < 3u) return false;
    for (uint i = 0u; i < n; i++) {
        vec2 a = shadow[i], b = shadow[i + 1u < n ? i + 1u : 0u];
        vec2 e = b - a, w = x - a;
        if (e.x * w.y - e.y * w.x < 0.0) return false;
    }
    return true;
}

void main()
{
    vec2 x = pixel_point(gl_FragCoord.xy);
    out_colour = vec4(in_shadow(x) ? vec3(0.0) : pc.direct.rgb, 0.0);
}
