# Third-party packages, all from Debian 12 (scripts/install-deps.sh). Their headers enter as
# SYSTEM includes so that our warning flags do not apply to them.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Bullet: the double-precision build (defines BT_USE_DOUBLE_PRECISION). Debian's
# BulletConfig.cmake holds relative paths, so pkg-config it is.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

# EGL (GLVND's libEGL) is linked; libOSMesa is loaded at run time (render/src/osmesa_context.cpp)
# and no GL library is linked at all: every GL call goes through the context's own proc-address
# lookup (render/src/gl_api.hpp).
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# tinygltf (Debian builds it as a shared library): the GLB of `softplan view`.
find_package(TinyGLTF REQUIRED)
# FreeType: the text on frames (render/src/annotation.cpp).
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)

# OMPL gives variables only; wrap them in an INTERFACE target with SYSTEM includes and drop
# library entries that do not exist (Debian lists boost dev symlinks it does not depend on).
find_package(ompl 1.5 REQUIRED)
add_library(softplan_ompl INTERFACE)
target_include_directories(softplan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
set(_softplan_ompl_libs "")
foreach(_lib IN LISTS OMPL_LIBRARIES)
  if(IS_ABSOLUTE "${_lib}" AND NOT EXISTS "${_lib}")
    continue()
  endif()
  list(APPEND _softplan_ompl_libs "${_lib}")
endforeach()
target_link_libraries(softplan_ompl INTERFACE ${_softplan_ompl_libs} Eigen3::Eigen)

if(SOFTPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SOFTPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
