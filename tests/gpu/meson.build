# GPU tests: real Vulkan (lavapipe on CI machines) with the validation layer on; any
# validation message fails the test.
gpu_test_env = ['CAUSTICS_VALIDATION=1']

test('sweep_gpu',
  executable('test_sweep_gpu', 'test_sweep_gpu.c',
    include_directories : test_inc,
    dependencies : [gpu_dep, m_dep]),
  env : gpu_test_env, suite : 'gpu', timeout : 120)

test('render_synthetic',
  executable('test_render_synthetic', 'test_render_synthetic.c',
    include_directories : test_inc,
    dependencies : [gpu_dep, optics_dep, m_dep]),
  env : gpu_test_env, suite : 'gpu', timeout : 120)

# The extent fit's weighted quantile by selection (CPU only: quantile.c compiled in directly).
test('extent_quantile',
  executable('test_quantile',
    ['test_quantile.c', meson.project_source_root() / 'src/gpu/quantile.c'],
    include_directories : [test_inc, src_inc],
    dependencies : [m_dep]),
  suite : 'unit')

# The image writers (CPU only).
test('image_io',
  executable('test_image', 'test_image.c',
    include_directories : test_inc,
    dependencies : [io_dep, stb_dep, m_dep]),
  args : [meson.current_build_dir()], suite : 'unit')

# The render command on the shipped models: energy, outputs, bad sizes.
test('render_models', find_program('python3'),
  args : [files('test_render_models.py'), caustics_exe, models_dir, meson.current_build_dir()],
  env : gpu_test_env, suite : 'gpu', timeout : 600)

# The default scene against its golden image (relative L2, stated in the script).
test('render_golden', find_program('python3'),
  args : [files('test_golden.py'), caustics_exe, models_dir,
          test_data_dir / 'golden/brilliant.pfm', meson.current_build_dir()],
  env : gpu_test_env, suite : 'gpu', timeout : 300)

# No dispersion renders as one sample and white; the analytic rainbow has no gaps.
test('render_spectrum', find_program('python3'),
  args : [files('test_render_spectrum.py'), caustics_exe, models_dir, meson.current_build_dir()],
  env : gpu_test_env, suite : 'gpu', timeout : 300)
