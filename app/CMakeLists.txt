# prehensile-cli: the headless command. Links core (and the OSMesa renderer); no Qt.
add_executable(prehensile-cli cli/main.cpp cli/solve_command.cpp)
target_link_libraries(prehensile-cli PRIVATE prehensile_core)
if(TARGET prehensile_render AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/cli/render_command.cpp")
  target_sources(prehensile-cli PRIVATE cli/render_command.cpp)
  target_link_libraries(prehensile-cli PRIVATE prehensile_render)
else()
  target_sources(prehensile-cli PRIVATE cli/render_unavailable.cpp)
endif()
target_compile_definitions(prehensile-cli PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PREHENSILE_VERSION="${PROJECT_VERSION}")
