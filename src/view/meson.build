# The GLFW viewer, built when GLFW is found (option viewer). Placeholder until it lands.
view_dep = declare_dependency(include_directories : src_inc)
