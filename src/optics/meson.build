# n(lambda), Fresnel and polarisation, spectra and wavelength samples.
optics_lib = static_library('cx_optics',
  files('ior.c', 'attenuation.c', 'fresnel.c', 'spectrum.c', 'cie_tables.c'),
  include_directories : src_inc,
  dependencies : [common_dep])
optics_dep = declare_dependency(link_with : optics_lib,
  include_directories : src_inc,
  dependencies : [common_dep, m_dep])
