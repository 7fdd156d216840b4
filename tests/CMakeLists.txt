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
)

frep_add_test_binary(frep_field_tests
  field/conformance_test.cpp
  field/interval_eval_test.cpp
  field/gradient_eval_test.cpp
  field/paper_equations_test.cpp
  field/blends_test.cpp
  field/transforms_test.cpp
  field/sampled_surface_test.cpp
  field/bounds_test.cpp
)

frep_add_test_binary(frep_mesh_tests
  mesh/mesher_test.cpp
  mesh/sharpen_test.cpp
  mesh/mesh_io_test.cpp
)
