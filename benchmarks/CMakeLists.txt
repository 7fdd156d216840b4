# SPDX-License-Identifier: MIT
# Benchmark programs (Google Benchmark). Not tests: their figures go in the README.
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE frep benchmark::benchmark)
frep_target_defaults(bench_field)
add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE frep benchmark::benchmark)
frep_target_defaults(bench_mesh)
