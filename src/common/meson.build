common_lib = static_library('cx_common', 'diag.c',
  include_directories : src_inc)
common_dep = declare_dependency(link_with : common_lib,
  include_directories : [src_inc, config_inc], dependencies : m_dep)
