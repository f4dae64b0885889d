// Overlay colour; glyph colours are sRGB-encoded bytes, decoded so the swapchain shows them.
#version 460

layout(location = 0) in vec4 v_colour;
layout(location = 0) out vec4 out_colour;

void main() { out_colour = vec4(pow(v_colour.rgb, vec3(2.2)), v_colour.a); }
