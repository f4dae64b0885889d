# Vulkan context and passes. Placeholder until its sources land.
gpu_dep = declare_dependency(include_directories : src_inc,
  dependencies : [common_dep, trace_dep, vulkan_dep])
