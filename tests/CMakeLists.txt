include(GoogleTest)
file(GLOB PREHENSILE_CORE_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp")
# The independent checkers (support/), shared by the test suite and the property runner.
add_library(prehensile_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/solution_checker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/urdf_model.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/geometry_checker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/mesh_file.cpp)
target_include_directories(prehensile_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prehensile_test_support PUBLIC Eigen3::Eigen urdfdom::urdfdom_model fcl
  nlohmann_json::nlohmann_json assimp::assimp)
add_executable(core_tests ${PREHENSILE_CORE_TESTS})
target_link_libraries(core_tests PRIVATE prehensile_core prehensile_test_support GTest::gtest
  GTest::gtest_main urdfdom::urdfdom_model fcl nlohmann_json::nlohmann_json assimp::assimp)
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(core_tests PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PREHENSILE_CLI="$<TARGET_FILE:prehensile-cli>")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# Its own binary: it replaces the global operator new to count allocations, which the
# sanitizers' allocators must keep for themselves.
if(NOT PREHENSILE_SANITIZE)
  add_executable(allocation_tests ${CMAKE_CURRENT_SOURCE_DIR}/allocation/evaluation_allocation_test.cpp)
  target_link_libraries(allocation_tests PRIVATE prehensile_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(allocation_tests PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")
  gtest_discover_tests(allocation_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
add_subdirectory(render)
if(PREHENSILE_BUILD_GUI AND TARGET prehensile_gui)
  add_subdirectory(gui)
endif()
add_subdirectory(plugins)
add_subdirectory(property)
