# SPDX-License-Identifier: MIT
add_executable(frep_cli main.cpp cli_common.cpp cmd_info.cpp cmd_check.cpp cmd_contact.cpp model_source.cpp
  cmd_render.cpp)
set_target_properties(frep_cli PROPERTIES OUTPUT_NAME frep)
target_link_libraries(frep_cli PRIVATE frep nlohmann_json::nlohmann_json)
frep_target_defaults(frep_cli)
if(FREP_BUILD_OPENSCAD)  # `frep export -o x.scad`
  target_sources(frep_cli PRIVATE cmd_scad.cpp)
  target_link_libraries(frep_cli PRIVATE frep_openscad)
  target_compile_definitions(frep_cli PRIVATE FREP_WITH_OPENSCAD)
endif()
if(FREP_BUILD_STEP)  # `frep export -o x.step`
  target_sources(frep_cli PRIVATE cmd_step.cpp)
  target_link_libraries(frep_cli PRIVATE frep_step)
  target_compile_definitions(frep_cli PRIVATE FREP_WITH_STEP)
endif()
install(TARGETS frep_cli RUNTIME DESTINATION bin)
