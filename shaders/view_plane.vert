// The receiving plane as one square around the caustic, two triangles from gl_VertexIndex.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(location = 0) out vec2 v_ab; // absolute plane coordinates

void main()
{
    const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1),
                                   vec2(1, 1), vec2(-1, 1));
    vec2 ab = fr.quad.xy + fr.quad.z * corners[gl_VertexIndex];
    vec3 world = fr.plane_n.xyz * fr.plane_n.w + fr.plane_u.xyz * ab.x + fr.plane_v.xyz * ab.y;
    v_ab = ab;
    gl_Position = view_proj() * vec4(world, 1.0);
}
