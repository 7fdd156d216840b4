# SPDX-License-Identifier: MIT
add_executable(frep_cli main.cpp cli_common.cpp cmd_info.cpp cmd_check.cpp model_source.cpp)
set_target_properties(frep_cli PROPERTIES OUTPUT_NAME frep)
target_link_libraries(frep_cli PRIVATE frep nlohmann_json::nlohmann_json)
frep_target_defaults(frep_cli)
install(TARGETS frep_cli RUNTIME DESTINATION bin)
