// A glassy look for the gem (not the physics, which the caustic carries): Schlick's Fresnel
// reflectance F = F0 + (1 − F0)(1 − cos θ)⁵ of a sky that brightens towards the plane's
// normal, a highlight towards the light, and a faint body tint; opacity follows F.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "view_common.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 0) out vec4 out_colour;

void main()
{
    vec3 v = normalize(fr.eye.xyz - v_world);
    vec3 n = normalize(v_normal);
    n = dot(n, v) < 0.0 ? -n : n;
    float cos_theta = clamp(dot(n, v), 0.0, 1.0);
    float f0 = fr.light.w;
    float f = f0 + (1.0 - f0) * pow(1.0 - cos_theta, 5.0);
    vec3 r = reflect(-v, n);
    float up = clamp(0.5 + 0.5 * dot(r, fr.plane_n.xyz), 0.0, 1.0);
    vec3 sky = mix(vec3(0.10, 0.11, 0.13), vec3(0.85, 0.9, 1.0), up);
    float highlight = pow(max(dot(r, -fr.light.xyz), 0.0), 48.0);
    vec3 rgb = fr.tint.rgb * 0.2 + f * sky + vec3(highlight);
    out_colour = vec4(rgb, clamp(0.3 + f + highlight, 0.0, 0.92));
}
