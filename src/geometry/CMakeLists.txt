# geometry: free-function kernel.
add_library(softplan_geometry STATIC
  tri_mesh.cpp
  mat3.cpp
  generators.cpp
  obj_io.cpp
  mesh_import.cpp
  mesh_text_check.cpp
  text_scanner.cpp
  off_io.cpp
  polygon_triangulation.cpp
  ply_check.cpp
  stl_check.cpp
  obj_mtllib_check.cpp
  collada_check.cpp
  collada_geometry_check.cpp
  glb_check.cpp
  json_depth_check.cpp
  text_position.cpp
  gltf_check.cpp
  gltf_buffers.cpp
  gltf_primitives.cpp
  mesh_references.cpp
  mesh_repair.cpp
  mesh_validation.cpp
  topology.cpp
  measures.cpp
  closest_point.cpp
  triangle_bvh.cpp
  body_rotation.cpp
  tet_topology.cpp
  tet_generators.cpp
  tet_io.cpp
  tet_io_text.cpp
  tet_io_tetgen.cpp
  tet_io_msh.cpp
  tet_io_vtk.cpp
  tet_io_vtu.cpp
  tet_validation.cpp
)
target_link_libraries(softplan_geometry PUBLIC softplan_base
  PRIVATE softplan_warnings tinyobjloader::tinyobjloader_double assimp::assimp Eigen3::Eigen
  nlohmann_json::nlohmann_json)
target_include_directories(softplan_geometry PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(softplan_geometry PRIVATE TINYOBJLOADER_USE_DOUBLE)
