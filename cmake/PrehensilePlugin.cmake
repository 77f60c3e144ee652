# prehensile_add_hand_plugin(<name> SOURCES <files...> [OUTPUT_DIRECTORY <dir>] [NO_INSTALL]
#                            [NO_METADATA])
# The one line a hand plugin needs, inside a Prehensile build and, through
# find_package(Prehensile), outside one (docs/writing-a-hand-plugin.md).
# (NO_INSTALL, or PREHENSILE_PLUGIN_NO_INSTALL set by the caller: no install rule, for tests)
# Builds lib<name>.so linked to the shared core (Prehensile::core), exporting only the plugin's
# entry point, and writes lib<name>.plugin.json beside it (plugin_metadata.hpp; NO_METADATA:
# not, for a library whose entry is broken on purpose). The output folder is OUTPUT_DIRECTORY,
# else ${PREHENSILE_PLUGIN_OUTPUT_DIR} if the caller set it, else the build's plugin folder
# (a Prehensile build) or the current binary folder (a plugin's own build).
function(prehensile_add_hand_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "NO_INSTALL;NO_METADATA" "OUTPUT_DIRECTORY" "SOURCES")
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
  # The metadata, read from the built library's entry by the host's CLI, so that it always
  # says what the library says.
  set(info_tool "")
  if(NOT ARG_NO_METADATA)
    if(PREHENSILE_PLUGIN_IN_TREE)
      set(info_tool "$<TARGET_FILE:prehensile-cli>")
      add_dependencies(${name} prehensile-cli)
    elseif(TARGET Prehensile::cli)
      set(info_tool "$<TARGET_FILE:Prehensile::cli>")
    endif()
  endif()
  if(info_tool)
    # No leak report from a sanitized CLI: it runs as a build step, not as a test.
    add_custom_command(TARGET ${name} POST_BUILD
      COMMAND "${CMAKE_COMMAND}" -E env ASAN_OPTIONS=detect_leaks=0
              "${info_tool}" plugin-info "$<TARGET_FILE:${name}>" --write
      COMMENT "Writing the metadata of ${name}"
      VERBATIM)
  endif()
  if(NOT ARG_NO_INSTALL AND NOT PREHENSILE_PLUGIN_NO_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION "${plugin_dir}")
    if(info_tool)
      install(FILES "${out}/lib${name}.plugin.json" DESTINATION "${plugin_dir}")
    endif()
  endif()
endfunction()
