# The Python bindings (docs/python.md): the extension module softplan._softplan (pybind11) and the
# pure-Python package softplan/ around it. The build tree's package is ${CMAKE_BINARY_DIR}/python
# (PYTHONPATH=build/python); `cmake --install` puts it into the interpreter's site-packages under
# the install prefix (SOFTPLAN_PYTHON_INSTALL_DIR).
if(NOT SOFTPLAN_BUILD_PYTHON)
  return()
endif()

set(Python_EXECUTABLE ${SOFTPLAN_PYTHON})
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no LTO (slow links, and the module runs the same object code as the CLI).
pybind11_add_module(softplan_python MODULE NO_EXTRAS
  module.cpp
  bindings.cpp
  scene_bindings.cpp
  simulator_bindings.cpp
  run_bindings.cpp
  render_bindings.cpp
)
target_link_libraries(softplan_python PRIVATE softplan_run softplan_render softplan_warnings)
target_include_directories(softplan_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
set(_package_dir ${CMAKE_BINARY_DIR}/python/softplan)
set_target_properties(softplan_python PROPERTIES
  OUTPUT_NAME _softplan
  LIBRARY_OUTPUT_DIRECTORY ${_package_dir})
# The pure-Python part, its type stubs and the PEP 561 marker are copied beside the module
# whenever they change (a target of their own: editing one relinks nothing).
set(_package_files __init__.py _errors.py __init__.pyi _softplan.pyi py.typed)
set(_package_copies)
foreach(_file IN LISTS _package_files)
  add_custom_command(OUTPUT ${_package_dir}/${_file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/softplan/${_file}
            ${_package_dir}/${_file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/softplan/${_file})
  list(APPEND _package_copies ${_package_dir}/${_file})
endforeach()
add_custom_target(softplan_python_files ALL DEPENDS ${_package_copies})
add_dependencies(softplan_python softplan_python_files)

# site-packages relative to the interpreter's prefix (Debian: local/lib/python3.X/dist-packages),
# placed under CMAKE_INSTALL_PREFIX.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_config_var('platbase')))"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SOFTPLAN_PYTHON_INSTALL_DIR ${_site} CACHE STRING
    "Where `cmake --install` puts the softplan Python package, relative to the prefix")
install(TARGETS softplan_python LIBRARY DESTINATION ${SOFTPLAN_PYTHON_INSTALL_DIR}/softplan)
list(TRANSFORM _package_files PREPEND softplan/)
install(FILES ${_package_files} DESTINATION ${SOFTPLAN_PYTHON_INSTALL_DIR}/softplan)
