# SPDX-License-Identifier: MIT
# libFuzzer targets (clang only). scripts/fuzz.sh builds them with the sanitizers and runs them.
add_executable(frep_parser_fuzz frep_parser_fuzz.cpp)
target_link_libraries(frep_parser_fuzz PRIVATE frep_exchange)
target_compile_options(frep_parser_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(frep_parser_fuzz PRIVATE -fsanitize=fuzzer)
frep_target_defaults(frep_parser_fuzz)
