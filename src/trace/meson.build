# The CPU beam tracer. Placeholder until its sources land.
trace_dep = declare_dependency(include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep])
