# Hand plugins: shared libraries loaded at run time (core/include/prehensile/core/plugin/).
# prehensile_add_hand_plugin() (cmake/PrehensilePlugin.cmake, installed with the package) is the
# one line a plugin needs; the template and the tests use it too. See
# docs/writing-a-hand-plugin.md.

# Where the build puts plugins: lib/prehensile/plugins beside the core library, as installed,
# which is where the core looks. Cached (internal) so that the tests see it from any folder.
set(PREHENSILE_PLUGIN_BUILD_DIR "${PREHENSILE_LIBRARY_BUILD_DIR}/prehensile/plugins" CACHE INTERNAL "")
# Inside this build, plugins take their metadata from the CLI built here (app/).
set(PREHENSILE_PLUGIN_IN_TREE ON CACHE INTERNAL "")
include("${PROJECT_SOURCE_DIR}/cmake/PrehensilePlugin.cmake")

add_subdirectory(planar_two_finger)
add_subdirectory(schunk_sah)
add_subdirectory(barrett_bh)
