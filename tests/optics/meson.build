# tests of optics: n(lambda), Fresnel, Mueller calculus, spectra and wavelength samples
test('optics_ior', executable('test_optics_ior', 'test_ior.c',
    include_directories : test_inc, dependencies : optics_dep), suite : 'unit')
test('optics_fresnel', executable('test_optics_fresnel', 'test_fresnel.c',
    include_directories : test_inc, dependencies : optics_dep), suite : 'unit')
test('optics_mueller', executable('test_optics_mueller', 'test_mueller.c',
    include_directories : test_inc, dependencies : optics_dep), suite : 'unit')
test('optics_spectrum', executable('test_optics_spectrum', 'test_spectrum.c',
    include_directories : test_inc, dependencies : optics_dep),
  args : [test_data_dir], suite : 'unit')
test('optics_samples', executable('test_optics_samples', 'test_samples.c',
    include_directories : test_inc, dependencies : optics_dep), suite : 'unit')
