# SPDX-License-Identifier: MIT
# The Python module `frep` (pybind11), built for the interpreter FreeCAD embeds.

# FreeCAD embeds the system interpreter, so prefer it over whatever `python3` is first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the frep module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "Python 3 development files or pybind11 not found: the frep module is not built "
                  "(install python3-dev and pybind11-dev, see scripts/install_deps.sh)")
  return()
endif()

pybind11_add_module(frep_python MODULE
  module.cpp
  bind_model.cpp
  bind_mesh.cpp
)
set_target_properties(frep_python PROPERTIES OUTPUT_NAME frep
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(frep_python PRIVATE frep)
frep_target_defaults(frep_python)

# Exporters that live in their own targets, bound when they are part of the build.
if(TARGET frep_step)
  target_sources(frep_python PRIVATE bind_step.cpp)
  target_link_libraries(frep_python PRIVATE frep_step)
  target_compile_definitions(frep_python PRIVATE FREP_PYTHON_WITH_STEP=1)
endif()
if(TARGET frep_openscad)
  target_sources(frep_python PRIVATE bind_openscad.cpp)
  target_link_libraries(frep_python PRIVATE frep_openscad)
  target_compile_definitions(frep_python PRIVATE FREP_PYTHON_WITH_OPENSCAD=1)
endif()

# Where tests and scripts/install_workbench.sh find the module.
set(FREP_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "")
