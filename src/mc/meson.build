# The spectral Monte Carlo reference: shares only the scene and optics modules.
mc_lib = static_library('cx_mc',
  files('mc.c', 'mc_photon.c'),
  include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep, threads_dep])
mc_dep = declare_dependency(link_with : mc_lib,
  include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep, threads_dep, m_dep])
