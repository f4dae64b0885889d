# Scene loading and polyhedron build (unit suite: run under the sanitizers in CI).
test('scene_polyhedron',
  executable('test_scene_polyhedron', 'test_polyhedron.c',
    include_directories : test_inc, dependencies : scene_dep),
  suite : 'unit')
test('scene_loader',
  executable('test_scene_loader', 'test_loader.c',
    include_directories : test_inc, dependencies : scene_dep),
  args : [test_data_dir, models_dir],
  suite : 'unit', timeout : 300)
test('scene_models',
  executable('test_scene_models', 'test_models.c',
    include_directories : test_inc, dependencies : [scene_dep, optics_dep]),
  args : [models_dir],
  suite : 'unit')
