/* The one header shared by the C renderer and the GLSL shaders: descriptor bindings,
 * workgroup sizes, and the std430 layouts of every buffer record.
 *
 * Included from C (which sees plain typedef'd structs of floats and uint32_t, size-checked
 * against std430 below) and from GLSL (VULKAN is defined there, and the same macros expand to
 * GLSL structs). #defines and struct layouts only: no code.
 *
 * Coordinates. Every world position reaches the GPU as float relative to a world anchor near
 * the casters (subtracted in double on the CPU), so float precision is relative to the scene's
 * size and not to its distance from the origin. The plane has an orthonormal basis (u, v) and
 * normal n; plane point (a, b) is world point anchor + a u + b v + (offset along n). For the
 * horizontal plane (n = +y), u = +x and v = +z: image columns run along world x and rows (top
 * row first) along world z, seen from above. */
#ifndef CAUSTICS_GPU_LAYOUT_H
#define CAUSTICS_GPU_LAYOUT_H

/* ---- descriptor set 0: storage buffers, then texel views of some ---------------------- */
#define GPU_BINDING_VERTICES 0    /* gpu_vertex[]: batch vertex ray origins (input) */
#define GPU_BINDING_BEAMS 1       /* gpu_beam[]: per-beam direction, colour, flux (input) */
#define GPU_BINDING_BATCHES 2     /* gpu_batch[] (input) */
#define GPU_BINDING_PLANE 3       /* vec2[]: projected polygons, (S + 2) · V per batch */
#define GPU_BINDING_SWEEPS 4      /* gpu_sweep[]: one record per draw */
#define GPU_BINDING_HULLS 5       /* vec2[]: sweep hulls (analytic mode) */
#define GPU_BINDING_DRAWS 6       /* VkDrawIndirectCommand[] as uvec4, 3 ranges of sweep_count:
                                   * every record's command with its list in firstVertex
                                   * (sweeps.comp), then the commands that draw the records
                                   * shaded at points and those whose polygon flips, packed
                                   * (compact.comp) */
#define GPU_BINDING_SHADOW 7      /* vec2[]: the casters' shadow, a convex polygon (input) */
#define GPU_BINDING_DRAWS_PIXEL 8 /* VkDrawIndirectCommand[]: the commands that draw the records
                                   * shaded once per pixel, packed */
#define GPU_BINDING_COUNTERS 9    /* uint[GPU_COUNTER_COUNT]: what the compute pass counts */
#define GPU_BINDING_EDGES 10      /* vec4[]: analytic sweeps' edges (sweep_edge: k, g), 2 per edge,
                                   * at the record's hull_first (a hull has room for 2n points) */
#define GPU_BINDING_DRAW_ORDER 11 /* uint[]: the records of each draw list, list after list
                                   * (compact.comp); a command's instance i / K draws the record
                                   * at place i / K (K blend steps, else 1) */
#define GPU_BUFFER_COUNT 12       /* the storage buffers above, one per binding */
/* Buffers again, as uniform texel buffers, for the shaders that only read them once an earlier
 * pass has written them: a CPU device loads a storage buffer lane by lane, each component
 * behind a branch, and texels as one gather. */
#define GPU_BINDING_EDGE_TEXELS 12   /* the edges, RGBA32F: one texel per vec4 */
#define GPU_BINDING_PLANE_TEXELS 13  /* the plane vertices, RG32F: one texel per vec2 */
#define GPU_BINDING_HULL_TEXELS 14   /* the hulls, RG32F: one texel per vec2 */
/* Records as RGBA32UI texels, floats by their bits (a float texel format need not keep the
 * bits of a uint): gpu_sweep in 7 texels, gpu_batch in 2, gpu_vertex in 1; gpu_beam, all
 * floats, as 2 RGBA32F texels. */
#define GPU_BINDING_SWEEP_TEXELS 15
#define GPU_BINDING_BATCH_TEXELS 16
#define GPU_BINDING_BEAM_TEXELS 17
#define GPU_BINDING_VERTEX_TEXELS 18
#define GPU_BINDING_ORDER_TEXELS 19 /* the draw order, R32UI */
#define GPU_BINDING_DRAW_TEXELS 20  /* the draw commands, RGBA32UI */
#define GPU_BINDING_COUNT 21
#define GPU_TEXEL_VIEW_COUNT (GPU_BINDING_COUNT - GPU_BUFFER_COUNT)

/* Counters: records with a focus side (zero area: its flux spread over the hull or splatted
 * into one pixel, DESIGN §7). */
#define GPU_COUNTER_FOCUS 0
/* Then the commands of each draw list (GPU_COUNTER_DRAWS + GPU_LIST_*), which
 * vkCmdDrawIndirectCount draws. */
#define GPU_COUNTER_DRAWS 1
#define GPU_COUNTER_COUNT 4

/* The draw lists a record can be in (sweeps.comp, compact.comp): shaded at points of the pixel,
 * shaded so by the variant that tests both orientations, shaded once per pixel; or none, when
 * it draws nothing. */
#define GPU_LIST_POINTS 0
#define GPU_LIST_FLIP 1
#define GPU_LIST_PIXEL 2
#define GPU_LIST_NONE 3

#define GPU_WORKGROUP_SIZE 64

/* Specialisation constant of caustic.frag: the points per pixel the caustic is evaluated at
 * (4, or 1 for a preview), fixed per renderer. A constant, not a push constant: CPU devices run
 * both sides of a branch, loops included, so the other count's code would cost every pixel. */
#define GPU_SPEC_POINTS_PER_PIXEL 0

/* Integration modes (DESIGN §6). */
#define GPU_MODE_ANALYTIC 0
#define GPU_MODE_DISCRETE 1
#define GPU_MODE_BLEND 2

/* Kinds of draw record. */
#define GPU_SWEEP_HULL 0 /* rasterise the hull; per pixel the exact t-integral plus flat parts */
#define GPU_SWEEP_POLY 1 /* rasterise polygon lerp(a, b, t) (t = 0: flat; blend: K instances) */
#define GPU_SWEEP_EXACT 2 /* small: polygons a and b flat, deposited by exact pixel coverage */

/* Flat polygons (discrete mode, single samples), and sweeps or blends whose P_a ∪ P_b fits in a
 * box of at most this many pixels, are deposited as flat polygons (a sweep: P_a and P_b, each
 * with half its flux), weighted per pixel by the exact area of polygon ∩ pixel: point sampling of a feature of a few pixels misses or
 * doubles a large share of its energy (a focus can carry per cents of the plane flux), while a
 * rainbow that spans a few pixels has no colour gradient to lose. */
#define GPU_EXACT_MAX_PIXELS 16.0

/* How far (in pixels) the box of a record deposited by exact pixel coverage grows on every
 * side: a pixel that meets the box has its centre within half a pixel of it, and the target's
 * one sample is the centre; the rest is a margin for the rasteriser's rounding. */
#define GPU_BOX_GROWTH 0.525

/* Polygons of more vertices than the sweep maths takes (SWEEP_MAX_VERTICES in sweep.glsl)
 * are drawn flat per sample, as in discrete mode. */
#define GPU_SWEEP_MAX_VERTICES 64

/* Plane vertices' rounding, in float ulps of their coordinates' magnitude (sweeps.comp,
 * plane_noise): edges shorter than that are dead. Each vertex is a float ray's foot, a few ulps
 * of the distances it spans; an edge is a difference of two, and a black end's vertex
 * 2 P - Q triples its error. */
#define GPU_PLANE_NOISE_ULPS 32.0

/* Float tolerance of a zero area: an area at most this times the squared size of its polygon
 * is a focus (a point or a segment), whose flux is splatted into the pixel holding the mean of
 * its vertices so that no energy is lost (the rule of src/gpu/sweep.h). */
#define GPU_SINGULAR_REL 1e-5

#ifdef VULKAN
#define GPU_STRUCT_BEGIN(name) struct name {
#define GPU_STRUCT_END(name) };
#define GPU_VEC4(x) vec4 x
#define GPU_VEC3(x) vec3 x
#define GPU_VEC2(x) vec2 x
#define GPU_UINT(x) uint x
#define GPU_FLOAT(x) float x
#else
#include <stdint.h>
#define GPU_STRUCT_BEGIN(name) typedef struct name {
#define GPU_STRUCT_END(name) } name;
#define GPU_VEC4(x) float x[4]
#define GPU_VEC3(x) float x[3]
#define GPU_VEC2(x) float x[2]
#define GPU_UINT(x) uint32_t x
#define GPU_FLOAT(x) float x
#endif

/* One vertex ray of a batch: sample s, vertex i of the batch's matched polygons. */
GPU_STRUCT_BEGIN(gpu_vertex)
    GPU_VEC3(origin);      /* on the exit face, relative to the anchor */
    GPU_UINT(batch);       /* index into the batch array */
GPU_STRUCT_END(gpu_vertex)

/* One exit beam (one sample of a batch). */
GPU_STRUCT_BEGIN(gpu_beam)
    GPU_VEC4(colour);      /* rgb: the sample's colour per unit luminous flux; a: flux Φ */
    GPU_VEC4(dir);         /* xyz: unit direction of travel */
GPU_STRUCT_END(gpu_beam)

/* A run of S consecutive samples with matched V-vertex polygons, all reaching the plane. */
GPU_STRUCT_BEGIN(gpu_batch)
    GPU_UINT(vertex_first); /* gpu_vertex index of sample 0, vertex 0; sample s at + s·V */
    GPU_UINT(vertex_count); /* V */
    GPU_UINT(sample_count); /* S */
    GPU_UINT(beam_first);   /* gpu_beam index of sample 0 */
    GPU_UINT(plane_first);  /* plane slot 0 (the virtual black start); sample s in slot s + 1 */
    GPU_UINT(sweep_first);  /* first draw record */
    GPU_UINT(sweep_count);
    GPU_UINT(hull_first);   /* record j's hull at hull_first + j · max(2V, 4) */
GPU_STRUCT_END(gpu_batch)

/* One draw: a sweep between polygons a and b, or a flat polygon. The fragment deposits
 *   HULL: c_a (W_a · m + f_a) + c_b (W_b · m + f_b),  m = sweep_coverage_split (when w ≠ 0):
 *         one sweep (W_a · m = w_a i0, W_b · m = w_b i1), or a virtual black end and the
 *         sweep it extends, joined (sweep_record_weights)
 *   POLY: c_a w_a (1 − t) + c_b w_b t               over polygon lerp(a, b, t) (exact: times
 *         |lerp(a, b, t) ∩ pixel| / |pixel|, drawn over the polygon's box grown by
 *         GPU_BOX_GROWTH pixels)
 *   EXACT: (c_a w_a |a ∩ pixel| + c_b w_b |b ∩ pixel|) / |pixel|, over the hull (the box of
 *          a ∪ b grown by GPU_BOX_GROWTH pixels, so every pixel that meets a or b is shaded)
 * where c is colour.rgb, w is colour.w, W is weight and f = spread. */
GPU_STRUCT_BEGIN(gpu_sweep)
    GPU_VEC4(colour_a);    /* rgb: sample a's colour per unit luminous flux; w: its weight */
    GPU_VEC4(colour_b);
    GPU_VEC2(origin);      /* per-sweep origin subtracted before the coverage maths */
    GPU_VEC2(spread);      /* irradiance spread evenly over the hull (singular sides) */
    GPU_UINT(poly_a);      /* plane vertex index of polygon a's vertex 0 */
    GPU_UINT(poly_b);
    GPU_UINT(vertex_count);
    GPU_UINT(kind);        /* GPU_SWEEP_* */
    GPU_UINT(hull_first);
    GPU_UINT(hull_count);
    GPU_UINT(exact);       /* POLY: 1 = drawn over its grown box, times its exact pixel coverage */
    GPU_FLOAT(orientation); /* HULL with edges: sweep_orientation, by which the edges are turned */
    GPU_VEC4(weight_a);    /* HULL: the weights of c_a on the split moments (sweep_record_weights) */
    GPU_VEC4(weight_b);
GPU_STRUCT_END(gpu_sweep)

/* Push constants shared by every stage (≤ 128 bytes, the guaranteed minimum). */
GPU_STRUCT_BEGIN(gpu_push)
    GPU_VEC4(plane_normal); /* xyz: unit normal; w: plane offset n·x relative to the anchor */
    GPU_VEC4(plane_u);      /* xyz: first in-plane axis (image columns) */
    GPU_VEC4(plane_v);      /* xyz: second in-plane axis (image rows, top row first) */
    GPU_VEC4(extent);       /* x0, z0, x1, z1 in plane coordinates relative to the anchor */
    GPU_VEC4(direct);       /* rgb: direct irradiance × light colour outside the shadow */
    GPU_UINT(vertex_count); /* gpu_vertex records */
    GPU_UINT(batch_count);
    GPU_UINT(sweep_count);
    GPU_UINT(mode);         /* GPU_MODE_* */
    GPU_UINT(blend_k);      /* K for blend mode */
    GPU_UINT(width);
    GPU_UINT(height);
    GPU_UINT(shadow_count); /* vertices of the shadow polygon, 0 = no shadow */
    GPU_FLOAT(dilate);      /* pixels by which jittered records' hulls grow (gpu_dilate_pixels) */
GPU_STRUCT_END(gpu_push)

#ifndef VULKAN
_Static_assert(sizeof(gpu_vertex) == 16, "gpu_vertex must match std430");
_Static_assert(sizeof(gpu_beam) == 32, "gpu_beam must match std430");
_Static_assert(sizeof(gpu_batch) == 32, "gpu_batch must match std430");
_Static_assert(sizeof(gpu_sweep) == 112, "gpu_sweep must match std430 (and 7 texels)");
_Static_assert(sizeof(gpu_push) == 116, "gpu_push must match std430");
#endif

#endif
