# SPDX-License-Identifier: MIT
# One library per layer (static unless BUILD_SHARED_LIBS); links go one way: field -> model,
# mesh -> field.

add_library(frep_model
  src/error.cpp
  src/suggest.cpp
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
  src/model/gear_geometry.cpp
  src/model/gear.cpp
  src/model/gear_bevel.cpp
)
target_include_directories(frep_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(frep_model PUBLIC Eigen3::Eigen)
frep_target_defaults(frep_model)

add_library(frep_field
  src/field/opcode.cpp
  src/field/external.cpp
  src/field/ellipsoid_distance.cpp
  src/field/tape.cpp
  src/field/lowering.cpp
  src/field/point_eval.cpp
  src/field/batch_eval.cpp
  src/field/interval_eval.cpp
  src/field/specialize.cpp
  src/field/gradient_eval.cpp
  src/field/local_gradient_eval.cpp
  src/field/parametric_rows.cpp
  src/field/parametric_tessellation.cpp
  src/field/sampled_surface.cpp
  src/field/bounds.cpp
  src/field/lower_gear.cpp
  src/field/lower_distance.cpp
  src/field/lower_arrays.cpp
)
target_link_libraries(frep_field PUBLIC frep_model PRIVATE Boost::boost)
# errno is never read; without it sqrt can be vectorised (the values are the same). No FMA
# contraction in its AVX clones, so every operation rounds as in the scalar evaluator.
set_source_files_properties(src/field/batch_eval.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
# The interval evaluator switches the rounding mode: without -frounding-math the compiler may
# fold Boost's -((-x) * y) (x * y rounded down) into x * y and merge it with the rounded-up
# product, which makes a point interval of a product that is not exact.
set_source_files_properties(src/field/interval_eval.cpp PROPERTIES
  COMPILE_OPTIONS "-frounding-math;-ffp-contract=off")
frep_target_defaults(frep_field)
# The lowering and the bounds switch over every node kind: a kind added to the table without
# its lowering fails the build here (CONTRIBUTING.md).
target_compile_options(frep_field PRIVATE -Werror=switch)

add_library(frep_mesh
  src/mesh/tri_mesh.cpp
  src/mesh/mesher.cpp
  src/mesh/sharpen.cpp
  src/mesh/sharpen_repair.cpp
  src/mesh/openmesh_bridge.cpp
  src/mesh/triangle_grid.cpp
  src/mesh/boundary_smoothing.cpp
  src/mesh/decimate.cpp
  src/mesh/tolerance.cpp
  src/mesh/volume_balance.cpp
  src/mesh/parametric_mesher.cpp
  src/mesh/validate.cpp
  src/mesh/validate_cgal.cpp
  src/mesh/mass_properties.cpp
  src/mesh/contact.cpp
)
target_link_libraries(frep_mesh PUBLIC frep_field PRIVATE Threads::Threads CGAL::CGAL)
# OpenMesh stays inside the mesh operations' .cpp files (src/mesh/openmesh_bridge.hpp).
target_link_libraries(frep_mesh PRIVATE OpenMeshCore OpenMeshTools)
frep_target_defaults(frep_mesh)

add_library(frep_parts
  src/parts/samples.cpp
  src/parts/material.cpp
  src/parts/parameter.cpp
  src/parts/part.cpp
  src/parts/note.cpp
  src/parts/catalogue.cpp
  src/parts/ball_bearing.cpp
  src/parts/spring.cpp
  src/parts/roller_chain.cpp
  src/parts/rivet.cpp
  src/parts/corkscrew.cpp
  src/parts/gears.cpp
  src/parts/fasteners.cpp
)
target_link_libraries(frep_parts PUBLIC frep_model)
frep_target_defaults(frep_parts)

# The .frep text format (reader, writer), the part library path, the mesh files (STL, OBJ,
# OFF, PLY; 3MF on libzip and expat, which stay inside src/exchange/mesh_io/), and the
# exporters' planning walk.
add_library(frep_exchange
  src/exchange/frep_lexer.cpp
  src/exchange/frep_parser.cpp
  src/exchange/frep_builtins.cpp
  src/exchange/frep_eval.cpp
  src/exchange/frep_calls.cpp
  src/exchange/frep_reader.cpp
  src/exchange/frep_writer.cpp
  src/exchange/part_library.cpp
  src/exchange/native_plan.cpp
  src/exchange/mesh_io.cpp
  src/exchange/mesh_io/io_common.cpp
  src/exchange/mesh_io/stl.cpp
  src/exchange/mesh_io/obj.cpp
  src/exchange/mesh_io/off.cpp
  src/exchange/mesh_io/ply.cpp
  src/exchange/mesh_io/threemf.cpp
)
target_link_libraries(frep_exchange PUBLIC frep_model frep_parts frep_field frep_mesh
  PRIVATE PkgConfig::LIBZIP EXPAT::EXPAT)
frep_target_defaults(frep_exchange)

# STEP export and BRep lowering on OpenCASCADE, kept out of `frep` so that only its users link
# OCCT. OCCT stays inside src/exchange/step/ (public headers: exchange/step_writer.hpp, brep.hpp).
if(FREP_BUILD_STEP)
  add_library(frep_step
    src/exchange/step/brep_ops.cpp
    src/exchange/step/step_check.cpp
    src/exchange/step/exact_support.cpp
    src/exchange/step/lower_bevel.cpp
    src/exchange/step/lower_exact.cpp
    src/exchange/step/lower_thread.cpp
    src/exchange/step/surface_check.cpp
    src/exchange/step/lower_gear.cpp
    src/exchange/step/mesh_solid.cpp
    src/exchange/step/step_reader.cpp
    src/exchange/step/step_writer.cpp
    src/exchange/step/mesh_bodies.cpp
  )
  target_link_libraries(frep_step PUBLIC frep_exchange frep_mesh frep_field)
  target_include_directories(frep_step SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(frep_step PRIVATE TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo
    TKTopAlgo TKPrim TKBO TKBool TKShHealing TKOffset TKFillet TKMesh TKXSBase TKSTEPBase TKSTEP
    TKSTEP209 TKSTEPAttr TKXCAF TKXDESTEP TKLCAF TKCAF TKCDF)
  frep_target_defaults(frep_step)
endif()

# Shaded PNG previews of models and meshes (frep render); libpng stays inside png.cpp.
find_package(PNG REQUIRED)
add_library(frep_render
  src/exchange/render/render.cpp
  src/exchange/render/mesh_bodies.cpp
  src/exchange/render/png.cpp
)
target_link_libraries(frep_render PUBLIC frep_exchange frep_mesh PRIVATE PNG::PNG Threads::Threads)
frep_target_defaults(frep_render)

# The whole core as one target for users of the library.
add_library(frep INTERFACE)
target_link_libraries(frep INTERFACE frep_model frep_field frep_mesh frep_parts frep_exchange)
target_link_libraries(frep INTERFACE frep_render)
