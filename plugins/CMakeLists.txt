# Hand plugins: shared libraries loaded at run time (core/include/prehensile/core/plugin/).
# prehensile_add_hand_plugin() is the one line a plugin needs; the template and the tests use
# it too. See docs/writing-a-hand-plugin.md.

# Where the build puts plugins; the loader looks here (and in the installed folder) by default.
# Cached (internal) so that the function below and the tests see them from any folder.
set(PREHENSILE_PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/lib/prehensile/plugins" CACHE INTERNAL "")
set(PREHENSILE_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_PREFIX}/lib/prehensile/plugins" CACHE INTERNAL "")
# Only the registry's source needs the folders, so the rest of the core does not rebuild.
set_property(SOURCE "${PROJECT_SOURCE_DIR}/core/src/plugin/hand_registry.cpp"
  DIRECTORY "${PROJECT_SOURCE_DIR}/core" APPEND PROPERTY COMPILE_DEFINITIONS
  "PREHENSILE_PLUGIN_BUILD_DIR=\"${PREHENSILE_PLUGIN_BUILD_DIR}\""
  "PREHENSILE_PLUGIN_INSTALL_DIR=\"${PREHENSILE_PLUGIN_INSTALL_DIR}\"")

# prehensile_add_hand_plugin(<name> SOURCES <files...> [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
# (NO_INSTALL, or PREHENSILE_PLUGIN_NO_INSTALL set by the caller: no install rule, for tests)
# Builds lib<name>.so against the core, exporting only the plugin's entry point. The output
# folder is OUTPUT_DIRECTORY, else ${PREHENSILE_PLUGIN_OUTPUT_DIR} if the caller set it, else
# the build's plugin folder.
function(prehensile_add_hand_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES")
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "prehensile_add_hand_plugin(${name}): no SOURCES")
  endif()
  set(out "${ARG_OUTPUT_DIRECTORY}")
  if(NOT out AND PREHENSILE_PLUGIN_OUTPUT_DIR)
    set(out "${PREHENSILE_PLUGIN_OUTPUT_DIR}")
  endif()
  if(NOT out)
    set(out "${PREHENSILE_PLUGIN_BUILD_DIR}")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  # The core is linked statically into each plugin; its symbols stay hidden (exclude-libs) so
  # that two plugins, or a plugin and the host, never bind to each other's copy.
  target_link_libraries(${name} PRIVATE Prehensile::core)
  target_link_options(${name} PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${out}")
  if(NOT ARG_NO_INSTALL AND NOT PREHENSILE_PLUGIN_NO_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION lib/prehensile/plugins)
  endif()
endfunction()

add_subdirectory(planar_two_finger)
add_subdirectory(schunk_sah)
add_subdirectory(barrett_bh)
