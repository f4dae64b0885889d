// Gem faces and facet edges in world space.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;

void main()
{
    v_world = a_position;
    v_normal = a_normal;
    gl_Position = view_proj() * vec4(a_position, 1.0);
}
