cli_sources = files(
  'main.c',
  'cli_common.c',
  'cli_progress.c',
  'cmd_info.c',
  'cmd_trace.c',
  'cmd_render.c',
  'cmd_bench.c',
  'bench_trace.c',
  'bench_render.c',
  'cmd_view.c',
  'cmd_mc.c',
  'cmd_report.c',
)
cli_c_args = ['-DCAUSTICS_SOURCE_DIR="' + meson.project_source_root() + '"']
# The executable itself is declared at the top level so that it lands at build/caustics.
