project('caustics', ['c', 'cpp'],
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0.0',
  default_options : [
    'c_std=c17',
    'cpp_std=c++17',
    'warning_level=3',
    'buildtype=debugoptimized',
    'b_ndebug=if-release',
    # The tracer's inner loop calls the optics and geometry helpers across files: inlined at
    # link time it runs about 5 % faster (bench trace). Sanitizer and fuzzing builds turn it off.
    'b_lto=true',
  ])

cc = meson.get_compiler('c')
# -fno-math-errno: nothing reads errno after sqrt and its kin, so they compile to the bare
# instruction instead of one with a branch to the library for negative arguments.
add_project_arguments(cc.get_supported_arguments([
    '-D_DEFAULT_SOURCE',
    '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes',
    '-Wno-unused-parameter',
    '-fno-math-errno',
  ]), language : 'c')

# Fuzzing builds instrument all the code for coverage; the targets add the libFuzzer main.
if get_option('fuzz')
  add_project_arguments('-fsanitize=fuzzer-no-link', language : ['c', 'cpp'])
endif

m_dep = cc.find_library('m', required : true)
threads_dep = dependency('threads')
vulkan_dep = dependency('vulkan', version : '>= 1.3')
stb_dep = dependency('stb')
png_dep = dependency('libpng')
tinygltf_dep = dependency('tinygltf')
glfw_dep = dependency('glfw3', required : get_option('viewer'))
glslang = find_program('glslangValidator')

conf = configuration_data()
conf.set_quoted('CAUSTICS_VERSION', meson.project_version())
conf.set('CAUSTICS_HAVE_VIEWER', glfw_dep.found() ? 1 : 0)
configure_file(output : 'caustics_config.h', configuration : conf)
config_inc = include_directories('.')

src_inc = include_directories('src')

# Modules, in the one-way order of the data: scene -> optics -> trace -> gpu -> io.
subdir('src/common')
subdir('src/scene')
subdir('src/optics')
subdir('src/trace')
subdir('src/mc')
subdir('shaders')
subdir('src/io')
subdir('src/gpu')
subdir('src/view')
subdir('src/report')
subdir('src/cli')
caustics_exe = executable('caustics', cli_sources,
  include_directories : src_inc,
  c_args : cli_c_args,
  dependencies : [common_dep, scene_dep, optics_dep, trace_dep, io_dep, gpu_dep, view_dep, mc_dep,
    report_dep])
subdir('tools')
subdir('tests')
