# The viewer end to end under a virtual X server (Xvfb) on the Vulkan device (lavapipe on CI),
# with the validation layer on: any validation message fails.
xvfb_run = find_program('xvfb-run', required : false)
if glfw_dep.found() and xvfb_run.found()
  test('view',
    xvfb_run,
    args : ['-a', '-s', '-screen 0 1600x1200x24', find_program('python3').full_path(),
            files('test_view.py'), caustics_exe, models_dir, test_data_dir,
            meson.current_build_dir()],
    env : ['CAUSTICS_VALIDATION=1'], suite : 'gpu', timeout : 600)
endif

# The trace a moving light runs ahead on a worker thread (src/view/view_ahead.c): no window.
if glfw_dep.found()
  test('view_ahead',
    executable('test_view_ahead', 'test_view_ahead.c',
      include_directories : test_inc,
      dependencies : [view_dep, trace_dep, scene_dep, common_dep, vulkan_dep]),
    args : [models_dir, test_data_dir / 'hostile' / 'not_json.gltf'], suite : 'unit',
    timeout : 120)
endif
