// GPU test of the sweep integral: one invocation per case evaluates sweep_coverage.
// Layout (std430, all in src/gpu/sweep_test_layout.h):
//   binding 0  readonly  vec2  vertices[]  case k: P_a[i] = vertices[first + i],
//                                          P_b[i] = vertices[first + n + i]
//   binding 1  readonly  uvec4 cases[]     { first, n, 0, 0 }
//   binding 2  readonly  vec2  points[]    the point x of case k
//   binding 3  writeonly vec2  results[]   (i0, i1) of case k
//   push constant        uint  case_count
#version 450
#extension GL_GOOGLE_include_directive : require

#include "../src/gpu/sweep_test_layout.h"

layout(local_size_x = SWEEP_TEST_WORKGROUP_SIZE) in;

layout(std430, binding = SWEEP_TEST_BINDING_VERTICES) readonly buffer Vertices { vec2 vertices[]; };
layout(std430, binding = SWEEP_TEST_BINDING_CASES) readonly buffer Cases { uvec4 cases[]; };
layout(std430, binding = SWEEP_TEST_BINDING_POINTS) readonly buffer Points { vec2 points[]; };
layout(std430, binding = SWEEP_TEST_BINDING_RESULTS) writeonly buffer Results { vec2 results[]; };
layout(push_constant) uniform Push { uint case_count; } push;

uint sweep_first;
uint sweep_n;

#define SWEEP_VERTEX_A(i) vertices[sweep_first + (i)]
#define SWEEP_VERTEX_B(i) vertices[sweep_first + sweep_n + (i)]
#include "sweep.glsl"

void main()
{
    uint k = gl_GlobalInvocationID.x;
    if (k >= push.case_count) return;
    sweep_first = cases[k].x;
    sweep_n = cases[k].y;
    results[k] = sweep_coverage(points[k], sweep_n);
}
