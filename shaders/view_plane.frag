// The plane in the caustic's extent (the middle cell of view_plane.vert): the caustic
// texture, tone mapped. Drawn only once there is a caustic image; the direct light alone
// (view_plane_direct.frag) covers the cell before that.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(set = 0, binding = VIEW_BINDING_PLANE) uniform sampler2D plane_image;

layout(location = 0) in vec2 v_st;
layout(location = 0) out vec4 out_colour;

void main() { out_colour = vec4(view_tone_map(texture(plane_image, v_st).rgb), 1.0); }
