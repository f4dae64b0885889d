/* Bindings and sizes of shaders/sweep_test.comp, the GPU-against-C test of the sweep
 * integral. Only #defines, so both C and GLSL include it. The buffers (std430):
 *
 *   binding 0  readonly  vec2  vertices[]  case k's P_a is vertices[first .. first + n − 1],
 *                                          its P_b follows at vertices[first + n .. first + 2n − 1]
 *   binding 1  readonly  uvec4 cases[]     { first, n, 0, 0 } per case
 *   binding 2  readonly  vec2  points[]    the plane point x of case k
 *   binding 3  writeonly vec4  results[]   sweep_coverage_split(x, n) of case k
 *   push constant        uint  case_count  cases k >= case_count are not written
 *                        uint  four        0: sweep_coverage; 1: sweep_coverage_edges4 at the
 *                                          points of k's group of four (k & ~3 .. k | 3)
 *
 * Dispatch ceil(case_count / SWEEP_TEST_WORKGROUP_SIZE) workgroups; compare against
 * sweep_coverage_split() from src/gpu/sweep.h, remembering the shader works in float. */
#ifndef CAUSTICS_SWEEP_TEST_LAYOUT_H
#define CAUSTICS_SWEEP_TEST_LAYOUT_H

#define SWEEP_TEST_WORKGROUP_SIZE 64
#define SWEEP_TEST_BINDING_VERTICES 0
#define SWEEP_TEST_BINDING_CASES 1
#define SWEEP_TEST_BINDING_POINTS 2
#define SWEEP_TEST_BINDING_RESULTS 3
#define SWEEP_TEST_PUSH_CONSTANT_BYTES 8

#endif
