# The GLFW viewer (caustics view), built when GLFW is found (option viewer). Without GLFW,
# view_dep is empty and caustics_config.h says CAUSTICS_HAVE_VIEWER 0, so the command only
# reports that it was not built.
if glfw_dep.found()
  view_sources = files(
    'view_ahead.c',
    'view_app.c',
    'view_camera.c',
    'view_draw.c',
    'view_gpu.c',
    'view_input.c',
    'view_report.c',
    'view_script.c',
    'view_text.c',
    'view_world.c',
  )
  view_lib = static_library('cx_view', view_sources, shader_headers,
    include_directories : [src_inc, shader_inc],
    dependencies : [common_dep, gpu_dep, trace_dep, scene_dep, optics_dep, io_dep, glfw_dep,
                    stb_dep, vulkan_dep, threads_dep, m_dep])
  view_dep = declare_dependency(link_with : view_lib,
    include_directories : src_inc,
    dependencies : [glfw_dep])
else
  view_dep = declare_dependency()
endif
