// Facet edges: thin light lines, so the cut reads through the glass.
#version 460

layout(location = 0) out vec4 out_colour;

void main() { out_colour = vec4(0.92, 0.96, 1.0, 0.55); }
