# GLSL compiled to SPIR-V at build time and embedded as C arrays (uint32_t <name>_spv[]), so
# the program never reads shader files at run time. glslang's depfile lets ninja track the
# includes (src/gpu/gpu_layout.h, sweep.glsl, bindings.glsl).
fs = import('fs')
shader_sources = [
  'project.comp',
  'sweeps.comp',
  'caustic.vert',
  'caustic.frag',
  'fill.frag',
  'direct.vert',
  'direct.frag',
]
if fs.exists('sweep_test.comp')
  shader_sources += 'sweep_test.comp'
endif

shader_headers = []
foreach s : shader_sources
  symbol = s.underscorify() + '_spv'
  shader_headers += custom_target(symbol,
    input : s,
    output : s + '.h',
    depfile : s + '.d',
    command : [glslang, '-V', '--target-env', 'vulkan1.3', '--quiet',
               '--depfile', '@DEPFILE@', '--vn', symbol,
               '-I' + meson.current_source_dir(),
               '-I' + meson.project_source_root() / 'src',
               '-o', '@OUTPUT@', '@INPUT@'])
endforeach
shader_inc = include_directories('.')
