# render_tests: the OSMesa renderer, images, cameras, grasp scenes and golden pictures.
file(GLOB PREHENSILE_RENDER_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
add_executable(render_tests ${PREHENSILE_RENDER_TESTS})
target_link_libraries(render_tests PRIVATE prehensile_render GTest::gtest GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PREHENSILE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  PREHENSILE_RENDER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PREHENSILE_RENDER_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The render command is tested through the real executable.
if(TARGET prehensile-cli)
  target_compile_definitions(render_tests PRIVATE PREHENSILE_CLI="$<TARGET_FILE:prehensile-cli>")
  add_dependencies(render_tests prehensile-cli)
endif()
