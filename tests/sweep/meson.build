# tests of the sweep integral: the C twin (src/gpu/sweep.c, compiled in directly, as
# src/gpu/meson.build builds the Vulkan module) and the GLSL include compiling.
test('sweep',
  executable('test_sweep',
    ['test_sweep.c', meson.project_source_root() / 'src/gpu/sweep.c'],
    include_directories : [test_inc, src_inc],
    dependencies : [common_dep, m_dep]),
  args : [meson.project_source_root() / 'shaders'],
  timeout : 120, # about 2.5 s; under the sanitizers about 12 s
  suite : 'unit')
test('sweep_glsl',
  glslang,
  args : ['-V', '--target-env', 'vulkan1.3',
    meson.project_source_root() / 'shaders/sweep_test.comp',
    '-o', meson.current_build_dir() / 'sweep_test.spv'],
  suite : 'unit')
# The shader itself against this twin runs on the device: tests/gpu (test_sweep_gpu).
