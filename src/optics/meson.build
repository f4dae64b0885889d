# n(lambda), Fresnel and polarisation, spectra. Placeholder until its sources land.
optics_dep = declare_dependency(include_directories : src_inc, dependencies : common_dep)
