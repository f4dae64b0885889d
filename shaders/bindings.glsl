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

// The CPU's inputs (vertices, beams, batches) are read through their texel views only, below.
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
layout(std430, set = 0, binding = GPU_BINDING_DRAW_ORDER) BINDINGS_ACCESS buffer DrawOrder {
    uint draw_order[];
};
layout(set = 0, binding = GPU_BINDING_EDGE_TEXELS) uniform samplerBuffer edge_texels;
layout(set = 0, binding = GPU_BINDING_PLANE_TEXELS) uniform samplerBuffer plane_texels;
layout(set = 0, binding = GPU_BINDING_HULL_TEXELS) uniform samplerBuffer hull_texels;
layout(set = 0, binding = GPU_BINDING_SWEEP_TEXELS) uniform usamplerBuffer sweep_texels;
layout(set = 0, binding = GPU_BINDING_BATCH_TEXELS) uniform usamplerBuffer batch_texels;
layout(set = 0, binding = GPU_BINDING_BEAM_TEXELS) uniform samplerBuffer beam_texels;
layout(set = 0, binding = GPU_BINDING_VERTEX_TEXELS) uniform usamplerBuffer vertex_texels;
layout(set = 0, binding = GPU_BINDING_ORDER_TEXELS) uniform usamplerBuffer order_texels;
layout(set = 0, binding = GPU_BINDING_DRAW_TEXELS) uniform usamplerBuffer draw_texels;

// Reads through the texel views, for the passes after the one that writes a buffer (the CPU
// writes the inputs before the frame). A field a shader does not use is not fetched.
vec2 plane_vertex(uint i) { return texelFetch(plane_texels, int(i)).xy; }
vec2 hull_vertex(uint i) { return texelFetch(hull_texels, int(i)).xy; }

gpu_sweep sweep_record(uint r)
{
    int at = 7 * int(r);
    gpu_sweep s;
    s.colour_a = uintBitsToFloat(texelFetch(sweep_texels, at));
    s.colour_b = uintBitsToFloat(texelFetch(sweep_texels, at + 1));
    vec4 place = uintBitsToFloat(texelFetch(sweep_texels, at + 2));
    s.origin = place.xy;
    s.spread = place.zw;
    uvec4 polygon = texelFetch(sweep_texels, at + 3);
    s.poly_a = polygon.x;
    s.poly_b = polygon.y;
    s.vertex_count = polygon.z;
    s.kind = polygon.w;
    uvec4 hull = texelFetch(sweep_texels, at + 4);
    s.hull_first = hull.x;
    s.hull_count = hull.y;
    s.exact = hull.z;
    s.orientation = uintBitsToFloat(hull.w);
    s.weight_a = uintBitsToFloat(texelFetch(sweep_texels, at + 5));
    s.weight_b = uintBitsToFloat(texelFetch(sweep_texels, at + 6));
    return s;
}

gpu_batch batch_record(uint b)
{
    uvec4 lo = texelFetch(batch_texels, 2 * int(b)), hi = texelFetch(batch_texels, 2 * int(b) + 1);
    return gpu_batch(lo.x, lo.y, lo.z, lo.w, hi.x, hi.y, hi.z, hi.w);
}

// Batch b's sweep_first alone (one fetch).
uint batch_sweep_first(uint b) { return texelFetch(batch_texels, 2 * int(b) + 1).y; }

vec4 beam_colour(uint b) { return texelFetch(beam_texels, 2 * int(b)); }
vec3 beam_dir(uint b) { return texelFetch(beam_texels, 2 * int(b) + 1).xyz; }

vec3 vertex_origin(uint i) { return uintBitsToFloat(texelFetch(vertex_texels, int(i)).xyz); }
uint vertex_batch(uint i) { return texelFetch(vertex_texels, int(i)).w; }

// The record drawn at place i of the draw order.
uint ordered_record(uint i) { return texelFetch(order_texels, int(i)).x; }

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
