// Overlay quads (stb_easy_font glyphs and their panels) in window pixels, top-left origin.
#version 460

layout(push_constant) uniform Screen { vec2 size; } screen;

layout(location = 0) in vec2 a_position;
layout(location = 1) in vec4 a_colour; // RGBA8, normalised
layout(location = 0) out vec4 v_colour;

void main()
{
    v_colour = a_colour;
    gl_Position = vec4(2.0 * a_position / screen.size - 1.0, 0.0, 1.0);
}
