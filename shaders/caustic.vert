// Rasterises each draw record once: a triangle fan over its hull (analytic sweeps, splats) or
// over its polygon at t (flat polygons; blend instance k at t = (k + 1/2)/K), pulled from the
// buffers by gl_VertexIndex and gl_InstanceIndex. Orthographic, straight down the plane normal.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(location = 0) flat out uint v_record;
layout(location = 1) flat out float v_t;

void main()
{
    uint instance = uint(gl_InstanceIndex);
    bool blend = pc.mode == GPU_MODE_BLEND;
    uint record = blend ? instance / pc.blend_k : instance;
    gpu_sweep rec = sweeps[record];
    uint corner = uint(gl_VertexIndex) % 3u, triangle = uint(gl_VertexIndex) / 3u;
    uint index = corner == 0u ? 0u : triangle + corner;
    vec2 p;
    float t = 0.0;
    if (rec.kind == GPU_SWEEP_HULL) {
        p = hulls[rec.hull_first + index];
    } else {
        if (blend && rec.poly_a != rec.poly_b)
            t = (float(instance % pc.blend_k) + 0.5) / float(pc.blend_k);
        p = mix(plane[rec.poly_a + index], plane[rec.poly_b + index], t);
    }
    v_record = record;
    v_t = t;
    gl_Position = plane_to_clip(p);
}
