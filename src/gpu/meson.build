# Vulkan context, the renderer's passes, and the C twin of the sweep maths. The renderer reads
# the tracer's structs but calls none of its code, so it takes the tracer's headers only
# (programs that trace link the tracer themselves); from the scene it uses the plane's axes.
gpu_sources = files(
  'vk_context.c',
  'vk_swapchain.c',
  'gpu_plan.c',
  'gpu_extent.c',
  'quantile.c',
  'gpu_pipelines.c',
  'gpu_render.c',
  'sweep.c',
)
gpu_trace_headers = trace_dep.partial_dependency(includes : true, compile_args : true)
gpu_lib = static_library('cx_gpu', gpu_sources, shader_headers,
  include_directories : [src_inc, shader_inc],
  dependencies : [common_dep, scene_dep, vulkan_dep, gpu_trace_headers, io_dep, m_dep,
                  threads_dep])
gpu_dep = declare_dependency(link_with : gpu_lib,
  include_directories : [src_inc, shader_inc],
  sources : shader_headers,
  dependencies : [common_dep, scene_dep, gpu_trace_headers, vulkan_dep, io_dep])
