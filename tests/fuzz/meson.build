# libFuzzer targets, built with -Dfuzz=true under clang (tools/setup.sh test does), run for a
# fixed short time in the 'fuzz' suite. Seeds: the checked-in corpus (seeds/: small scenes that
# load and trace, stiff variants of the cube, regressions), the hostile files, the sample GLBs,
# the models.
if get_option('fuzz')
  fuzz_flags = ['-fsanitize=fuzzer']
  fuzz_gltf = executable('fuzz_gltf', 'fuzz_gltf.c',
    c_args : fuzz_flags, link_args : fuzz_flags,
    dependencies : [scene_dep, trace_dep, optics_dep])
  fuzz_seconds = get_option('buildtype') == 'debug' ? '20' : '60'
  test('fuzz_gltf', find_program('run_fuzz.sh'),
    args : [fuzz_gltf, meson.current_build_dir() / 'fuzz_gltf.work', fuzz_seconds,
            meson.current_source_dir() / 'seeds', test_data_dir / 'hostile',
            test_data_dir / 'gltf-samples/Box/glTF-Binary',
            test_data_dir / 'gltf-samples/Box/glTF-Embedded', models_dir],
    suite : 'fuzz', timeout : 300)
endif
