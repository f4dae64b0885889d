// The virtual black ends where extrapolating vertex by vertex would not do (DESIGN §3): one
// invocation per batch of at least two samples, after the projection (project.comp), which
// writes every black end as P_0 = 2 P_1 - P_2 and P_{S+1} = 2 P_S - P_{S-1} (paper §5.2,
// Eq. 1 and 2). Where the sweep between an end sample and that polygon would not keep every
// polygon convex and of one orientation, the black end becomes the end polygon moved on by its
// mean's step from its neighbour: a translation, whose sweep always does. Matched polygons
// whose edges turn from one sample to the next extrapolate to polygons that cross themselves;
// their edges no longer bound them, so the coverage would miss what the weights count. The
// double twin is sweep_black_end (src/gpu/sweep.c).
#version 460
#extension GL_GOOGLE_include_directive : require

#define BINDINGS_WRITE
#include "bindings.glsl"

layout(local_size_x = GPU_WORKGROUP_SIZE) in;

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

vec2 g_near[GPU_SWEEP_MAX_VERTICES], g_far[GPU_SWEEP_MAX_VERTICES];

vec2 extrapolated(uint k) { return 2.0 * g_near[k] - g_far[k]; }

// sweep_extrapolation_convex for g_near, g_far: both ends of one orientation, and each
// vertex's turn, a quadratic in t, >= 0 on [0, 1] (to 1e-5 of the squared size).
bool extrapolation_convex(uint v)
{
    float area_a = 0.0, area_b = 0.0, ext = 0.0;
    vec2 a0 = extrapolated(0u), b0 = g_near[0];
    for (uint k = 1u; k + 1u < v; k++) {
        vec2 ai = extrapolated(k) - a0, aj = extrapolated(k + 1u) - a0;
        vec2 bi = g_near[k] - b0, bj = g_near[k + 1u] - b0;
        area_a += cross2(ai, aj);
        area_b += cross2(bi, bj);
        ext = max(ext, max(abs(ai.x) + abs(ai.y), abs(bi.x) + abs(bi.y)));
    }
    if (area_a * area_b < 0.0) return false;
    float sigma = area_a + area_b < 0.0 ? -1.0 : 1.0, tol = 1e-5 * ext * ext;
    for (uint j = 0u; j < v; j++) {
        uint j1 = j + 1u < v ? j + 1u : 0u, j2 = j1 + 1u < v ? j1 + 1u : 0u;
        vec2 ea0 = extrapolated(j1) - extrapolated(j), ea1 = extrapolated(j2) - extrapolated(j1);
        vec2 eb0 = g_near[j1] - g_near[j], eb1 = g_near[j2] - g_near[j1];
        float t0 = sigma * cross2(ea0, ea1), t2 = sigma * cross2(eb0, eb1);
        float t1 = sigma * 0.5 * (cross2(ea0, eb1) + cross2(eb0, ea1));
        if (t0 < -tol || t2 < -tol || t1 < -sqrt(max(t0, 0.0) * max(t2, 0.0)) - tol) return false;
    }
    return true;
}

// The black end in slot `end` beside the polygon in slot `near`, away from slot `far`.
void black_end(gpu_batch b, uint end, uint near, uint far)
{
    uint v = b.vertex_count, base = b.plane_first;
    vec2 step = vec2(0.0);
    for (uint k = 0u; k < v; k++) {
        g_near[k] = plane_vertex(base + near * v + k);
        g_far[k] = plane_vertex(base + far * v + k);
        step += g_near[k] - g_far[k];
    }
    if (extrapolation_convex(v)) return; // project.comp's stands
    step /= float(v);
    for (uint k = 0u; k < v; k++) plane[base + end * v + k] = g_near[k] + step;
}

void main()
{
    uint index = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x *
                 GPU_WORKGROUP_SIZE;
    if (index >= pc.batch_count) return;
    gpu_batch b = batch_record(index);
    uint s = b.sample_count;
    if (s < 2u || b.vertex_count > uint(GPU_SWEEP_MAX_VERTICES)) return;
    black_end(b, 0u, 1u, 2u);
    black_end(b, s + 1u, s, s - 1u);
}
