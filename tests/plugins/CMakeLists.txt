# Hand plugin tests: the shipped plugins, real tiny broken plugins (one per way of failing),
# and the template built here as an out-of-tree plugin would be.
set(PLUGIN_TEST_BROKEN_DIR "${CMAKE_CURRENT_BINARY_DIR}/broken")
set(PLUGIN_TEST_OOT_DIR "${CMAKE_CURRENT_BINARY_DIR}/out_of_tree")
set(PREHENSILE_PLUGIN_NO_INSTALL ON)

foreach(broken wrong_api abi_mismatch throws ghost_link invalid_hand)
  # The other API version has no metadata to read; the rest do (their entries are whole).
  set(no_metadata)
  if(broken STREQUAL "wrong_api")
    set(no_metadata NO_METADATA)
  endif()
  prehensile_add_hand_plugin(test_plugin_${broken} SOURCES broken/${broken}.cpp
    OUTPUT_DIRECTORY "${PLUGIN_TEST_BROKEN_DIR}" ${no_metadata})
endforeach()
target_compile_definitions(test_plugin_ghost_link PRIVATE
  GHOST_SIDECAR="${CMAKE_CURRENT_SOURCE_DIR}/data/hands/ghost_link/ghost_link.hand.json")
add_library(test_plugin_no_entry MODULE broken/no_entry.cpp)
set_target_properties(test_plugin_no_entry PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${PLUGIN_TEST_BROKEN_DIR}")
# A file with a plugin's name that is not a shared library at all.
file(WRITE "${PLUGIN_TEST_BROKEN_DIR}/libnot_a_plugin.so" "this is a text file, not an ELF library\n")

# The template, as a user's plugin: its own folder, not the build's plugin folder.
set(PREHENSILE_PLUGIN_OUTPUT_DIR "${PLUGIN_TEST_OOT_DIR}")
add_subdirectory("${PROJECT_SOURCE_DIR}/plugins/template" "${CMAKE_CURRENT_BINARY_DIR}/template")

add_executable(plugin_tests hand_plugin_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../support/solution_checker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../support/urdf_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../support/mesh_file.cpp)
target_link_libraries(plugin_tests PRIVATE prehensile_core GTest::gtest GTest::gtest_main
  urdfdom::urdfdom_model fcl nlohmann_json::nlohmann_json assimp::assimp)
target_include_directories(plugin_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(plugin_tests prehensile_hand_planar_two_finger prehensile_hand_schunk_sah
  prehensile_hand_barrett_bh my_hand_plugin test_plugin_wrong_api test_plugin_abi_mismatch
  test_plugin_throws test_plugin_ghost_link test_plugin_invalid_hand test_plugin_no_entry
  prehensile-cli)
target_compile_definitions(plugin_tests PRIVATE
  PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PLUGIN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PLUGIN_BUILD_DIR="${PREHENSILE_PLUGIN_BUILD_DIR}"
  PLUGIN_BROKEN_DIR="${PLUGIN_TEST_BROKEN_DIR}"
  PLUGIN_OOT_DIR="${PLUGIN_TEST_OOT_DIR}"
  PREHENSILE_CLI="$<TARGET_FILE:prehensile-cli>")
gtest_discover_tests(plugin_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
