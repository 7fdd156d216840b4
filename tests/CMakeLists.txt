# SPDX-License-Identifier: MIT
# One test binary per layer (cases named Class::method / function), registered with CTest.
include(GoogleTest)

function(frep_add_test_binary name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE frep GTest::gtest GTest::gtest_main)
  frep_target_defaults(${name})
  # GCC 12 reports false maybe-uninitialized warnings inside Eigen's SVD, which the tests use.
  target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "FREP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

frep_add_test_binary(frep_model_tests
  model/expr_test.cpp
  model/shape_test.cpp
  model/primitives_test.cpp
  model/transforms_test.cpp
  model/gear_geometry_test.cpp
)

frep_add_test_binary(frep_field_tests
  field/primitives_conformance_test.cpp
  field/operations_conformance_test.cpp
  field/evaluators_agree_test.cpp
  field/tape_test.cpp
  field/interval_eval_test.cpp
  field/specialize_test.cpp
  field/local_gradient_eval_test.cpp
  field/batch_eval_test.cpp
  field/gradient_eval_test.cpp
  field/paper_equations_test.cpp
  field/blends_test.cpp
  field/transforms_test.cpp
  field/sampled_surface_test.cpp
  field/bounds_test.cpp
  field/euclidean_offset_test.cpp
  field/bounds_soundness_test.cpp
  field/issue_16_lowering_test.cpp
)

frep_add_test_binary(frep_mesh_tests
  mesh/mesher_test.cpp
  mesh/sharpen_test.cpp
  mesh/samples_validity_test.cpp
  mesh/resolution_property_test.cpp
  mesh/tolerance_test.cpp
  mesh/tolerance_property_test.cpp
  mesh/validate_test.cpp
  mesh/mass_properties_test.cpp
  mesh/boundary_smoothing_test.cpp
  mesh/decimate_test.cpp
  mesh/parametric_mesher_test.cpp
  mesh/contact_test.cpp
)

frep_add_test_binary(frep_exchange_tests
  exchange/frep_reader_test.cpp
  exchange/frep_errors_test.cpp
  exchange/frep_writer_test.cpp
  exchange/part_library_test.cpp
  exchange/samples_test.cpp
  exchange/mesh_io_test.cpp
  exchange/legacy_files_test.cpp
  exchange/issue_16_depth_test.cpp
  parts/material_test.cpp
  parts/parameter_test.cpp
  parts/part_test.cpp
  parts/ball_bearing_test.cpp
  parts/spring_test.cpp
  parts/rivet_test.cpp
  parts/roller_chain_test.cpp
  parts/corkscrew_test.cpp
  parts/gears_test.cpp
  parts/bevel_worm_test.cpp
  parts/fasteners_test.cpp
)
# The 3MF tests open the package themselves to look at its XML; the legacy file tests read
# their recorded values from JSON.
target_link_libraries(frep_exchange_tests PRIVATE PkgConfig::LIBZIP nlohmann_json::nlohmann_json)

# The STEP writer, read back with OCCT; the CLI's STEP export; the file opened in FreeCAD.
if(TARGET frep_step)
  frep_add_test_binary(frep_step_tests
    step/step_read.cpp
    step/brep_test.cpp
    step/step_writer_test.cpp
    step/round_trip_test.cpp
    step/tolerance_volume_test.cpp
  )
  target_link_libraries(frep_step_tests PRIVATE frep_step TKernel TKMath TKG3d TKBRep TKGeomBase
    TKGeomAlgo TKTopAlgo TKXSBase TKSTEP TKXCAF TKXDESTEP TKLCAF TKCAF TKCDF)
  target_include_directories(frep_step_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_sources(frep_step_tests PRIVATE step/freecad_step_test.cpp)
  target_link_libraries(frep_step_tests PRIVATE nlohmann_json::nlohmann_json)
  if(TARGET frep_cli)
    target_sources(frep_step_tests PRIVATE step/step_cli_test.cpp)
    target_compile_definitions(frep_step_tests PRIVATE FREP_EXECUTABLE="$<TARGET_FILE:frep_cli>")
    add_dependencies(frep_step_tests frep_cli)
  endif()
endif()

# The frep program run as a child process: its path is compiled in, and it is built first.
if(TARGET frep_cli)
  frep_add_test_binary(frep_cli_tests cli/cli_test.cpp cli/model_source_test.cpp
    cli/cmd_contact_test.cpp)
  target_link_libraries(frep_cli_tests PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(frep_cli_tests PRIVATE FREP_EXECUTABLE="$<TARGET_FILE:frep_cli>")
  add_dependencies(frep_cli_tests frep_cli)
endif()

# PNG previews (frep_render): pictures with known projections, and `frep render` itself.
frep_add_test_binary(frep_render_tests exchange/render_test.cpp)
if(TARGET frep_cli)
  target_sources(frep_render_tests PRIVATE cli/render_cli_test.cpp)
  target_compile_definitions(frep_render_tests PRIVATE FREP_EXECUTABLE="$<TARGET_FILE:frep_cli>")
  add_dependencies(frep_render_tests frep_cli)
endif()

# The Python module with the interpreter it is built for, and the FreeCAD workbench driven in
# the real FreeCAD (registered only where FreeCAD is installed).
if(TARGET frep_python)
  add_subdirectory(python)
  add_subdirectory(freecad)
endif()
