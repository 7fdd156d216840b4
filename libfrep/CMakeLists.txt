# SPDX-License-Identifier: MIT
# One static library per layer; links go one way: field -> model, mesh -> field.

add_library(frep_model STATIC
  src/error.cpp
  src/geometry.cpp
  src/model/expr.cpp
  src/model/node_kind.cpp
  src/model/shape.cpp
  src/model/primitives.cpp
  src/model/formula.cpp
  src/model/parametric.cpp
  src/model/booleans.cpp
  src/model/blends.cpp
  src/model/transforms.cpp
  src/model/patterns.cpp
  src/model/modifiers.cpp
  src/model/sweep.cpp
)
target_include_directories(frep_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(frep_model PUBLIC Eigen3::Eigen)
frep_target_defaults(frep_model)

add_library(frep_field STATIC
  src/field/opcode.cpp
  src/field/external.cpp
  src/field/tape.cpp
  src/field/lowering.cpp
  src/field/point_eval.cpp
  src/field/batch_eval.cpp
  src/field/interval_eval.cpp
  src/field/gradient_eval.cpp
  src/field/sampled_surface.cpp
  src/field/bounds.cpp
)
target_link_libraries(frep_field PUBLIC frep_model PRIVATE Boost::boost)
frep_target_defaults(frep_field)

add_library(frep_mesh STATIC
  src/mesh/tri_mesh.cpp
  src/mesh/mesher.cpp
  src/mesh/sharpen.cpp
  src/mesh/triangle_overlap.cpp
  src/mesh/mesh_io.cpp
)
target_link_libraries(frep_mesh PUBLIC frep_field PRIVATE Threads::Threads)
frep_target_defaults(frep_mesh)

add_library(frep_parts STATIC
  src/parts/samples.cpp
)
target_link_libraries(frep_parts PUBLIC frep_model)
frep_target_defaults(frep_parts)

# The whole core as one target for users of the library.
add_library(frep INTERFACE)
target_link_libraries(frep INTERFACE frep_model frep_field frep_mesh frep_parts)
