# Suites: 'unit' (CPU, fast, run under ASan + UBSan in CI), 'cli' (the built program on
# files), 'gpu' (real Vulkan on lavapipe with the validation layer on).
test_inc = include_directories('.')
test_data_dir = meson.current_source_dir() / 'data'
models_dir = meson.project_source_root() / 'models'

subdir('scene')
subdir('optics')
subdir('trace')
subdir('mc')
subdir('sweep')
subdir('gpu')
subdir('cli')
subdir('view')
subdir('fuzz')
subdir('report')
subdir('stiff')
