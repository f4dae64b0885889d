# Stiff and extreme cases (DESIGN §7) and hostile input. CPU cases in the unit suite (run
# under the sanitizers in CI), renders in the gpu suite, the built program in the cli suite.
stiff_helpers = files('stiff.c', '../trace/fixtures.c')
foreach t : ['optics', 'scale']
  test('stiff_' + t,
    executable('test_stiff_' + t, 'test_stiff_' + t + '.c', stiff_helpers,
      include_directories : test_inc, dependencies : [trace_dep, m_dep]),
    suite : 'unit', timeout : 300) # under a second each; the 10⁶-triangle mesh ~10 s
endforeach

# Truncations and byte mutations of every model and fuzz seed, loaded and traced in-process.
test('hostile_models',
  executable('test_hostile', 'test_hostile.c', stiff_helpers,
    include_directories : test_inc, dependencies : [trace_dep, m_dep]),
  args : [models_dir, meson.project_source_root() / 'tests/fuzz/seeds'],
  suite : 'unit', timeout : 300)

# Bad option values, the beam budget and hostile files through the built program.
test('cli_hostile', find_program('python3'),
  args : [files('test_cli_hostile.py'), caustics_exe, models_dir, meson.current_build_dir()],
  suite : 'cli', timeout : 300)

# Stiff cases rendered on the device (lavapipe in CI) with the validation layer on.
test('stiff_render', find_program('python3'),
  args : [files('test_stiff_render.py'), caustics_exe, models_dir,
          meson.project_source_root() / 'tests/fuzz/seeds', meson.current_build_dir()],
  env : ['CAUSTICS_VALIDATION=1'], suite : 'gpu', timeout : 600)
