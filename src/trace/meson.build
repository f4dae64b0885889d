# The CPU beam tracer: exact polygon beams, batches, energy accounting.
trace_lib = static_library('cx_trace',
  files('trace.c', 'trace_beam.c', 'trace_geom.c', 'trace_batch.c', 'trace_parallel.c',
    'trace_store.c'),
  include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep, threads_dep])
trace_dep = declare_dependency(link_with : trace_lib,
  include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep, threads_dep])
