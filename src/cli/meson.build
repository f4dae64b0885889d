cli_sources = files(
  'main.c',
  'cli_common.c',
  'cmd_info.c',
  'cmd_trace.c',
  'cmd_render.c',
  'cmd_bench.c',
  'bench_trace.c',
  'bench_render.c',
  'cmd_view.c',
)
cli_c_args = ['-DCAUSTICS_SOURCE_DIR="' + meson.project_source_root() + '"']
caustics_exe = executable('caustics', cli_sources,
  include_directories : src_inc,
  c_args : cli_c_args,
  dependencies : [common_dep, scene_dep, optics_dep, trace_dep, io_dep, gpu_dep, view_dep])
