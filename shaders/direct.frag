// Direct light on the plane: E |cos θ| times the light's colour (pc.direct), times the part of
// the pixel outside the casters' shadow, the convex counter-clockwise polygon in the shadow
// buffer (DESIGN §2). Pixels the shadow's edge crosses get the exact uncovered fraction (the
// box clip of sweep.glsl), as the caustic's flat polygons do, so the two meet without a seam.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(location = 0) out vec4 out_colour;

vec2 g_origin;
#define SWEEP_VERTEX_A(i) (shadow[i] - g_origin)
#define SWEEP_VERTEX_B(i) (shadow[i] - g_origin)
#include "sweep.glsl"

// Fraction of the pixel [lo, hi] inside the shadow: 0 or 1 when the pixel lies wholly on one
// side of the boundary (its centre farther than its half-diagonal from the edges' lines), else
// the exact clipped area.
float shadow_fraction(vec2 lo, vec2 hi)
{
    uint n = pc.shadow_count;
    if (n < 3u) return 0.0;
    vec2 c = 0.5 * (lo + hi);
    float reach = 0.5 * length(hi - lo);
    bool inside = true;
    for (uint i = 0u; i < n; i++) {
        vec2 a = shadow[i], b = shadow[i + 1u < n ? i + 1u : 0u];
        vec2 e = b - a;
        float len = length(e);
        if (len == 0.0) continue;
        float dist = (e.x * (c.y - a.y) - e.y * (c.x - a.x)) / len; // > 0 inside
        if (dist < -reach) return 0.0;
        inside = inside && dist >= reach;
    }
    if (inside || n > uint(SWEEP_MAX_VERTICES)) return inside ? 1.0 : 0.0;
    g_origin = c;
    float area = sweep_polygon_box_area(0.0, n, lo - c, hi - c);
    return clamp(area / ((hi.x - lo.x) * (hi.y - lo.y)), 0.0, 1.0);
}

void main()
{
    vec2 p0 = pixel_point(floor(gl_FragCoord.xy)), p1 = pixel_point(floor(gl_FragCoord.xy) + 1.0);
    float lit = 1.0 - shadow_fraction(min(p0, p1), max(p0, p1));
    out_colour = vec4(pc.direct.rgb * lit, 0.0);
}
