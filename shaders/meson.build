# GLSL compiled to SPIR-V at build time and embedded as C arrays (uint32_t <name>_spv[]), so
# the program never reads shader files at run time. glslang's depfile lets ninja track the
# includes (src/gpu/gpu_layout.h, sweep.glsl, bindings.glsl).
fs = import('fs')
shader_sources = [
  'project.comp',
  'ends.comp',
  'sweeps.comp',
  'compact.comp',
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

# Each shader, and the variants compiled from one with a define: [name, source, defines].
# caustic.frag has one for the records deposited by exact pixel coverage and one for the
# sweeps whose polygon flips; sweep_test.comp one whose four-point form tests both
# orientations (see the sources).
shader_builds = []
foreach s : shader_sources
  shader_builds += [[s, s, []]]
endforeach
shader_builds += [['caustic_pixel.frag', 'caustic.frag', ['-DCAUSTIC_PER_PIXEL']],
                  ['caustic_flip.frag', 'caustic.frag', ['-DCAUSTIC_FLIPPING']]]
if fs.exists('sweep_test.comp')
  shader_builds += [['sweep_test_both.comp', 'sweep_test.comp', ['-DSWEEP_BOTH_ORIENTATIONS']]]
endif

shader_headers = []
foreach b : shader_builds
  symbol = b[0].underscorify() + '_spv'
  shader_headers += custom_target(symbol,
    input : b[1],
    output : b[0] + '.h',
    depfile : b[0] + '.d',
    command : [glslang, '-V', '--target-env', 'vulkan1.3', '--quiet'] + b[2] +
              ['--depfile', '@DEPFILE@', '--vn', symbol,
               '-I' + meson.current_source_dir(),
               '-I' + meson.project_source_root() / 'src',
               '-o', '@OUTPUT@', '@INPUT@'])
endforeach
shader_inc = include_directories('.')
