# glTF loading and polyhedron build. Placeholder until its sources land.
scene_dep = declare_dependency(include_directories : src_inc, dependencies : common_dep)
