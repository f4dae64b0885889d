# GLSL compiled to SPIR-V C headers at build time. Placeholder until shaders land.
shader_headers = []
