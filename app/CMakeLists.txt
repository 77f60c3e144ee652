# prehensile-cli: the headless command. Links core and the OSMesa renderer; no Qt.
# Every cli/*_command.cpp registers one sub-command (see cli/commands.hpp).
file(GLOB PREHENSILE_CLI_COMMANDS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*_command.cpp")
if(NOT TARGET prehensile_render)
  list(FILTER PREHENSILE_CLI_COMMANDS EXCLUDE REGEX "render_command\\.cpp$")
  list(APPEND PREHENSILE_CLI_COMMANDS cli/render_unavailable.cpp)
endif()
add_executable(prehensile-cli cli/main.cpp ${PREHENSILE_CLI_COMMANDS})
target_link_libraries(prehensile-cli PRIVATE prehensile_core)
if(TARGET prehensile_render)
  target_sources(prehensile-cli PRIVATE cli/hand_show.cpp)
  target_link_libraries(prehensile-cli PRIVATE prehensile_render)
  target_compile_definitions(prehensile-cli PRIVATE PREHENSILE_HAS_RENDER=1)
endif()
target_compile_definitions(prehensile-cli PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PREHENSILE_VERSION="${PROJECT_VERSION}")

if(PREHENSILE_BUILD_GUI AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt")
  add_subdirectory(gui)
endif()
