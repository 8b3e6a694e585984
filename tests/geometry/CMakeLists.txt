softplan_add_test(geometry_tests
  SOURCES
    generators_test.cpp
    measures_test.cpp
    mesh_validation_test.cpp
    topology_test.cpp
    obj_io_test.cpp
    mesh_import_test.cpp
    off_io_test.cpp
    polygon_triangulation_test.cpp
    gltf_check_test.cpp
    collada_check_test.cpp
    mesh_references_test.cpp
    mesh_repair_test.cpp
    closest_point_test.cpp
    triangle_bvh_test.cpp
    body_rotation_test.cpp
  LIBS softplan_geometry)
