// Rasterises each draw record once: a triangle fan over its hull (analytic sweeps, splats, exact
// records) or
// over its polygon at t (flat polygons; blend instance k at t = (k + 1/2)/K), pulled from the
// buffers by gl_VertexIndex and gl_InstanceIndex. Orthographic, straight down the plane normal.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(location = 0) flat out uint v_record;
layout(location = 1) flat out float v_t;
// The record's fields the per-sample fragment shader needs, loaded here once per vertex
// instead of once per sample.
layout(location = 2) flat out vec4 v_colour_a;
layout(location = 3) flat out vec4 v_colour_b;
layout(location = 4) flat out vec4 v_origin_spread;
// hull_first (where the edges are), vertex_count, kind, the orientation's float bits
layout(location = 5) flat out uvec4 v_fields;
layout(location = 6) flat out vec4 v_weight_a;
layout(location = 7) flat out vec4 v_weight_b;

// Corner c (0..3, counter-clockwise) of the box of lerp(a, b, t) grown by GPU_BOX_GROWTH pixels.
vec2 grown_box_corner(gpu_sweep rec, float t, uint c)
{
    vec2 lo = mix(plane_vertex(rec.poly_a), plane_vertex(rec.poly_b), t), hi = lo;
    for (uint i = 1u; i < rec.vertex_count; i++) {
        vec2 q = mix(plane_vertex(rec.poly_a + i), plane_vertex(rec.poly_b + i), t);
        lo = min(lo, q);
        hi = max(hi, q);
    }
    vec2 px = abs(pixel_size());
    lo -= GPU_BOX_GROWTH * px;
    hi += GPU_BOX_GROWTH * px;
    return vec2(c == 1u || c == 2u ? hi.x : lo.x, c >= 2u ? hi.y : lo.y);
}

void main()
{
    uint instance = uint(gl_InstanceIndex);
    bool blend = pc.mode == GPU_MODE_BLEND;
    uint record = ordered_record(blend ? instance / pc.blend_k : instance);
    gpu_sweep rec = sweep_record(record);
    uint index = uint(gl_VertexIndex);
    vec2 p;
    float t = 0.0;
    if (rec.kind != GPU_SWEEP_POLY) {
        p = hull_vertex(rec.hull_first + index); // grown already where jittered (sweeps.comp)
    } else {
        if (blend && rec.poly_a != rec.poly_b)
            t = (float(instance % pc.blend_k) + 0.5) / float(pc.blend_k);
        p = rec.exact == 1u ? grown_box_corner(rec, t, index)
                            : mix(plane_vertex(rec.poly_a + index),
                                  plane_vertex(rec.poly_b + index), t);
    }
    v_record = record;
    v_t = t;
    v_colour_a = rec.colour_a;
    v_colour_b = rec.colour_b;
    v_origin_spread = vec4(rec.origin, rec.spread);
    v_fields = uvec4(rec.hull_first, rec.vertex_count, rec.kind, floatBitsToUint(rec.orientation));
    v_weight_a = rec.weight_a;
    v_weight_b = rec.weight_b;
    gl_Position = plane_to_clip(p);
}
