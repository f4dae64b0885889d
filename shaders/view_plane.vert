// The receiving plane as one square around the caustic, cut into a 3 × 3 grid of cells by the
// lines of the caustic's extent: the middle cell (vertices 24..29) is the extent, which samples
// the caustic texture; the eight around it (0..23 and 30..53) see the direct light alone, so
// most of the screen needs no texture. Neighbouring cells share whole edges: no cracks.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(location = 0) out vec2 v_st; // where in the caustic's extent: 0..1 across it

void main()
{
    const uvec2 corners[6] = uvec2[](uvec2(0, 0), uvec2(1, 0), uvec2(1, 1), uvec2(0, 0),
                                     uvec2(1, 1), uvec2(0, 1));
    uint cell = uint(gl_VertexIndex) / 6u;
    uvec2 ij = uvec2(cell % 3u, cell / 3u) + corners[uint(gl_VertexIndex) % 6u];
    float h = fr.quad.z;
    float xs[4] = float[](fr.quad.x - h, fr.extent.x, fr.extent.z, fr.quad.x + h);
    float ys[4] = float[](fr.quad.y - h, fr.extent.y, fr.extent.w, fr.quad.y + h);
    vec2 ab = vec2(xs[ij.x], ys[ij.y]);
    vec3 world = fr.plane_n.xyz * fr.plane_n.w + fr.plane_u.xyz * ab.x + fr.plane_v.xyz * ab.y;
    v_st = (ab - fr.extent.xy) / (fr.extent.zw - fr.extent.xy); // affine: exact per vertex
    gl_Position = view_proj() * vec4(world, 1.0);
}
