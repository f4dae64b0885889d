# Image writers and JSON output. Depends on nothing above it.
io_sources = files('json.c', 'image.c')
io_lib = static_library('cx_io', io_sources,
  include_directories : src_inc,
  dependencies : [common_dep, png_dep])
io_dep = declare_dependency(link_with : io_lib, dependencies : [common_dep, png_dep])
