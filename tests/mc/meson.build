# The spectral Monte Carlo reference against closed forms (unit suite, each well under 20 s).
foreach t : ['slab', 'prism', 'determinism', 'noise']
  test('mc_' + t,
    executable('test_mc_' + t, 'test_mc_' + t + '.c',
      include_directories : test_inc, dependencies : [mc_dep, scene_dep, optics_dep]),
    args : [models_dir], suite : 'unit', timeout : 120)
endforeach
