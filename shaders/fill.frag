// The fill-rate floor for benchmarks: the same draws as caustic.frag, a constant colour.
#version 460

layout(location = 0) out vec4 out_colour;

void main() { out_colour = vec4(1.0e-6, 1.0e-6, 1.0e-6, 0.0); }
