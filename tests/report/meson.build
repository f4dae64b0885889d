# The report's maths (unit), the automatic wavelength count (unit, CPU tracer only), the two
# references against each other and the report command end to end (gpu: lavapipe in CI).
test('report_metrics',
  executable('test_report_metrics', 'test_metrics.c',
    include_directories : test_inc, dependencies : [report_dep, io_dep, m_dep]),
  args : [meson.current_build_dir()], suite : 'unit')
test('report_auto',
  executable('test_report_auto', 'test_auto.c',
    include_directories : test_inc, dependencies : [report_dep, trace_dep, m_dep]),
  args : [models_dir], suite : 'unit', timeout : 120)
test('report_references',
  executable('test_report_references', 'test_references.c',
    include_directories : test_inc, dependencies : [report_dep, mc_dep, m_dep]),
  args : [models_dir], env : gpu_test_env, suite : 'gpu', timeout : 300)
test('report_cli', find_program('python3'),
  args : [files('test_report_cli.py'), caustics_exe, models_dir, meson.current_build_dir()],
  env : gpu_test_env, suite : 'gpu', timeout : 120)
