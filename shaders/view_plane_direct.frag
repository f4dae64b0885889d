// The plane outside the caustic's extent: the direct light alone (the shadow always lies
// inside the extent), tone mapped as view_plane.frag does.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(location = 0) out vec4 out_colour;

void main() { out_colour = vec4(view_tone_map(fr.direct.rgb), 1.0); }
