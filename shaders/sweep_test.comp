// GPU test of the sweep integral: one invocation per case evaluates sweep_coverage_split, or, with
// push.four set, sweep_coverage_edges4 (edges turned by the sweep's orientation, as the compute
// pass writes them) at its case's point and the three others of its group of four (k & ~3 ..
// k | 3, on the same sweep), keeping its own point's result. Built twice: as is, and with
// SWEEP_BOTH_ORIENTATIONS for the four-point form that tests both (sweep.glsl).
// Layout (std430, all in src/gpu/sweep_test_layout.h):
//   binding 0  readonly  vec2  vertices[]  case k: P_a[i] = vertices[first + i],
//                                          P_b[i] = vertices[first + n + i]
//   binding 1  readonly  uvec4 cases[]     { first, n, 0, 0 }
//   binding 2  readonly  vec2  points[]    the point x of case k
//   binding 3  writeonly vec4  results[]   the split moments of case k
//   push constant        uint  case_count, four
#version 450
#extension GL_GOOGLE_include_directive : require

#include "../src/gpu/sweep_test_layout.h"

layout(local_size_x = SWEEP_TEST_WORKGROUP_SIZE) in;

layout(std430, binding = SWEEP_TEST_BINDING_VERTICES) readonly buffer Vertices { vec2 vertices[]; };
layout(std430, binding = SWEEP_TEST_BINDING_CASES) readonly buffer Cases { uvec4 cases[]; };
layout(std430, binding = SWEEP_TEST_BINDING_POINTS) readonly buffer Points { vec2 points[]; };
layout(std430, binding = SWEEP_TEST_BINDING_RESULTS) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Push { uint case_count, four; } push;

uint sweep_first;
uint sweep_n;
float sweep_turn; // the orientation the edges are turned by (0: as formed)

#define SWEEP_VERTEX_A(i) vertices[sweep_first + (i)]
#define SWEEP_VERTEX_B(i) vertices[sweep_first + sweep_n + (i)]
// The edges formed from the vertices as the fragment shader's are in the compute pass: turned
// by the sweep's orientation (sweep_edge_oriented) for the four-point form.
#define SWEEP_EDGE(i) sweep_edge_oriented(sweep_edge_affine(n, (i), tol, reach), sweep_turn)
#include "sweep.glsl"

void main()
{
    uint k = gl_GlobalInvocationID.x;
    if (k >= push.case_count) return;
    sweep_first = cases[k].x;
    sweep_n = cases[k].y;
    sweep_turn = 0.0;
    if (push.four == 0u) {
        results[k] = sweep_coverage_split(points[k], sweep_n);
        return;
    }
    vec4 xs, ys, m0, m1, m2, m3;
    uint group = k & ~3u;
    for (uint j = 0u; j < 4u; j++) {
        uint q = group + j < push.case_count && cases[group + j].xy == cases[k].xy ? group + j : k;
        xs[j] = points[q].x;
        ys[j] = points[q].y;
    }
    uint n = sweep_n;
    float tol = sweep_tolerance(n);
    if (!(tol < 3.0e38)) {
        results[k] = vec4(0.0);
        return;
    }
    sweep_turn = sweep_orientation(sweep_area_quadratic(n));
    sweep_coverage_edges4(xs, ys, n, tol, sweep_reach(n), sweep_turn, m0, m1, m2, m3);
    uint j = k & 3u;
    results[k] = vec4(m0[j], m1[j], m2[j], m3[j]);
}
