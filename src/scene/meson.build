# glTF loading (the one C++ file wraps tinygltf) and the polyhedron build.
scene_lib = static_library('cx_scene',
  files('scene.c', 'polyhedron.c', 'gltf_doc.cpp'),
  include_directories : src_inc,
  dependencies : [common_dep, tinygltf_dep, dependency('nlohmann_json'), stb_dep],
  cpp_args : ['-Wno-unused-parameter'],
  override_options : ['cpp_std=c++17'])
scene_dep = declare_dependency(link_with : scene_lib,
  include_directories : src_inc,
  dependencies : [common_dep, tinygltf_dep, m_dep])
