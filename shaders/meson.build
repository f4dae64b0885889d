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
  'view_plane.vert',
  'view_plane.frag',
  'view_plane_direct.frag',
  'view_gem.vert',
  'view_gem.frag',
  'view_edge.frag',
  'view_text.vert',
  'view_text.frag',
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
# The per-pixel variant of the caustic fragment shader (see caustic.frag).
shader_headers += custom_target('caustic_pixel_frag_spv',
  input : 'caustic.frag',
  output : 'caustic_pixel.frag.h',
  depfile : 'caustic_pixel.frag.d',
  command : [glslang, '-V', '--target-env', 'vulkan1.3', '--quiet', '-DCAUSTIC_PER_PIXEL',
             '--depfile', '@DEPFILE@', '--vn', 'caustic_pixel_frag_spv',
             '-I' + meson.current_source_dir(),
             '-I' + meson.project_source_root() / 'src',
             '-o', '@OUTPUT@', '@INPUT@'])
# The variant for sweeps whose polygon flips (see caustic.frag).
shader_headers += custom_target('caustic_flip_frag_spv',
  input : 'caustic.frag',
  output : 'caustic_flip.frag.h',
  depfile : 'caustic_flip.frag.d',
  command : [glslang, '-V', '--target-env', 'vulkan1.3', '--quiet', '-DCAUSTIC_FLIPPING',
             '--depfile', '@DEPFILE@', '--vn', 'caustic_flip_frag_spv',
             '-I' + meson.current_source_dir(),
             '-I' + meson.project_source_root() / 'src',
             '-o', '@OUTPUT@', '@INPUT@'])
if fs.exists('sweep_test.comp')
  shader_headers += custom_target('sweep_test_both_comp_spv',
    input : 'sweep_test.comp',
    output : 'sweep_test_both.comp.h',
    depfile : 'sweep_test_both.comp.d',
    command : [glslang, '-V', '--target-env', 'vulkan1.3', '--quiet',
               '-DSWEEP_BOTH_ORIENTATIONS', '--depfile', '@DEPFILE@',
               '--vn', 'sweep_test_both_comp_spv',
               '-I' + meson.current_source_dir(),
               '-I' + meson.project_source_root() / 'src',
               '-o', '@OUTPUT@', '@INPUT@'])
endif
shader_inc = include_directories('.')
