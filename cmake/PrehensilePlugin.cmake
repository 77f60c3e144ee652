# prehensile_add_hand_plugin(<name> SOURCES <files...> [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
# The one line a hand plugin needs, inside a Prehensile build and, through
# find_package(Prehensile), outside one (docs/writing-a-hand-plugin.md).
# (NO_INSTALL, or PREHENSILE_PLUGIN_NO_INSTALL set by the caller: no install rule, for tests)
# Builds lib<name>.so linked to the shared core (Prehensile::core), exporting only the plugin's
# entry point. The output folder is OUTPUT_DIRECTORY,
# else ${PREHENSILE_PLUGIN_OUTPUT_DIR} if the caller set it, else the build's plugin folder
# (a Prehensile build) or the current binary folder (a plugin's own build).
function(prehensile_add_hand_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES")
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "prehensile_add_hand_plugin(${name}): no SOURCES")
  endif()
  set(out "${ARG_OUTPUT_DIRECTORY}")
  if(NOT out AND PREHENSILE_PLUGIN_OUTPUT_DIR)
    set(out "${PREHENSILE_PLUGIN_OUTPUT_DIR}")
  endif()
  if(NOT out AND PREHENSILE_PLUGIN_BUILD_DIR)
    set(out "${PREHENSILE_PLUGIN_BUILD_DIR}")
  endif()
  if(NOT out)
    set(out "${CMAKE_CURRENT_BINARY_DIR}")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  # The host's own copy of the core: one set of globals and one allocator on both sides. The
  # ABI tag in the entry still guards against a plugin built with another compiler or core.
  target_link_libraries(${name} PRIVATE Prehensile::core)
  target_link_options(${name} PRIVATE "LINKER:--no-undefined")
  set(plugin_dir "${CMAKE_INSTALL_LIBDIR}")
  if(NOT plugin_dir)
    set(plugin_dir lib)
  endif()
  set(plugin_dir "${plugin_dir}/prehensile/plugins")
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${out}"
    # lib/prehensile/plugins/ -> lib/, where the core is installed.
    INSTALL_RPATH "$ORIGIN/../..")
  if(NOT ARG_NO_INSTALL AND NOT PREHENSILE_PLUGIN_NO_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION "${plugin_dir}")
  endif()
endfunction()
