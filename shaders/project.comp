// Projection (DESIGN §5): one invocation per batch vertex ray. Intersects the ray with the
// plane and stores its plane coordinates in the batch's slot for its sample; the first and
// last samples also write the virtual black ends, extrapolated vertex by vertex:
// P_0 = 2 P_1 - P_2 and P_{S+1} = 2 P_S - P_{S-1} (paper §5.2, Eq. 1 and 2), which ends.comp
// then replaces where their sweeps would not stay convex.
#version 460
#extension GL_GOOGLE_include_directive : require

#define BINDINGS_WRITE
#include "bindings.glsl"

layout(local_size_x = GPU_WORKGROUP_SIZE) in;

// Plane coordinates (relative to the anchor) of vertex ray `index`, of beam `beam`. Rays that
// start beyond the plane, or run parallel to it, stay at their origin's foot; the CPU sends
// only beams that reach the plane.
vec2 project_ray(uint index, uint beam)
{
    vec3 o = vertex_origin(index);
    vec3 dir = beam_dir(beam);
    vec3 n = pc.plane_normal.xyz;
    float denom = dot(n, dir);
    float t = abs(denom) > 0.0 ? (pc.plane_normal.w - dot(n, o)) / denom : 0.0;
    vec3 p = o + max(t, 0.0) * dir;
    return vec2(dot(p, pc.plane_u.xyz), dot(p, pc.plane_v.xyz));
}

void main()
{
    uint index = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x *
                 GPU_WORKGROUP_SIZE;
    if (index >= pc.vertex_count) return;
    gpu_batch b = batch_record(vertex_batch(index));
    uint k = index - b.vertex_first, v = b.vertex_count;
    uint s = k / v, i = k % v;
    vec2 p = project_ray(index, b.beam_first + s);
    plane[b.plane_first + (s + 1u) * v + i] = p;
    if (b.sample_count < 2u) return;
    if (s == 0u) {
        vec2 next = project_ray(index + v, b.beam_first + 1u);
        plane[b.plane_first + i] = 2.0 * p - next;
    }
    if (s == b.sample_count - 1u) {
        vec2 prev = project_ray(index - v, b.beam_first + s - 1u);
        plane[b.plane_first + (s + 2u) * v + i] = 2.0 * p - prev;
    }
}
