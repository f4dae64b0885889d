// The renderer's buffers and push constants, as laid out in src/gpu/gpu_layout.h. Every
// shader of the renderer includes this. The compute shaders define BINDINGS_WRITE first; the
// graphics stages see every buffer read-only (stores there need device features we do not ask).
#ifndef BINDINGS_GLSL
#define BINDINGS_GLSL

#ifdef BINDINGS_WRITE
#define BINDINGS_ACCESS
#else
#define BINDINGS_ACCESS readonly
#endif

#include "gpu/gpu_layout.h"

layout(std430, set = 0, binding = GPU_BINDING_VERTICES) readonly buffer Vertices {
    gpu_vertex vertices[];
};
layout(std430, set = 0, binding = GPU_BINDING_BEAMS) readonly buffer Beams { gpu_beam beams[]; };
layout(std430, set = 0, binding = GPU_BINDING_BATCHES) readonly buffer Batches {
    gpu_batch batches[];
};
layout(std430, set = 0, binding = GPU_BINDING_PLANE) BINDINGS_ACCESS buffer Plane { vec2 plane[]; };
layout(std430, set = 0, binding = GPU_BINDING_SWEEPS) BINDINGS_ACCESS buffer Sweeps { gpu_sweep sweeps[]; };
layout(std430, set = 0, binding = GPU_BINDING_HULLS) BINDINGS_ACCESS buffer Hulls { vec2 hulls[]; };
layout(std430, set = 0, binding = GPU_BINDING_DRAWS) BINDINGS_ACCESS buffer Draws { uvec4 draws[]; };
layout(std430, set = 0, binding = GPU_BINDING_SHADOW) readonly buffer Shadow { vec2 shadow[]; };
layout(std430, set = 0, binding = GPU_BINDING_DRAWS_PIXEL) BINDINGS_ACCESS buffer DrawsPixel {
    uvec4 draws_pixel[];
};
layout(std430, set = 0, binding = GPU_BINDING_COUNTERS) BINDINGS_ACCESS buffer Counters {
    uint counters[];
};
layout(std430, set = 0, binding = GPU_BINDING_EDGES) BINDINGS_ACCESS buffer Edges { vec4 edges[]; };
layout(set = 0, binding = GPU_BINDING_EDGE_TEXELS) uniform samplerBuffer edge_texels;
layout(set = 0, binding = GPU_BINDING_PLANE_TEXELS) uniform samplerBuffer plane_texels;

// Plane vertex i, through the texel view (passes after project.comp).
vec2 plane_vertex(uint i) { return texelFetch(plane_texels, int(i)).xy; }

layout(push_constant) uniform Push { gpu_push pc; };

// The plane point at framebuffer position frag: the centre of pixel column i, row j (top row 0),
// (i + 1/2, j + 1/2), is x0 + (i + 1/2)(x1 - x0)/W, z0 + (j + 1/2)(z1 - z0)/H.
vec2 pixel_point(vec2 frag)
{
    vec2 size = vec2(float(pc.width), float(pc.height));
    return pc.extent.xy + frag * ((pc.extent.zw - pc.extent.xy) / size);
}

// Sweeps whose deposit is the exact t-integral alone (no flat share spread over the hull) are
// drawn over their hull grown by pc.dilate pixels and evaluated at stratified points jittered
// per pixel, so every pixel they touch is shaded whole and averaged without the fixed sample
// pattern's bias along edges that follow the pixel grid.
bool jittered_record(gpu_sweep rec)
{
    return rec.kind == GPU_SWEEP_HULL && rec.spread == vec2(0.0) &&
           (rec.colour_a.w != 0.0 || rec.colour_b.w != 0.0);
}

vec2 pixel_size() { return (pc.extent.zw - pc.extent.xy) / vec2(float(pc.width), float(pc.height)); }

// Plane point -> clip space (Vulkan: y = -1 is the top row).
vec4 plane_to_clip(vec2 p)
{
    vec2 ndc = 2.0 * (p - pc.extent.xy) / (pc.extent.zw - pc.extent.xy) - 1.0;
    return vec4(ndc, 0.0, 1.0);
}

#endif
