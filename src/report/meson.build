# Error against run time: image metrics, timed frames, the automatic wavelength count, and
# the plot and contact sheet. Sits above the tracer and the renderer.
report_lib = static_library('cx_report',
  files('report_metrics.c', 'report_frame.c', 'report_auto.c', 'report_draw.c'),
  include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep, trace_dep, gpu_dep, io_dep, stb_dep, m_dep])
report_dep = declare_dependency(link_with : report_lib,
  include_directories : src_inc,
  dependencies : [common_dep, scene_dep, optics_dep, trace_dep, gpu_dep, io_dep, m_dep])
