# prehensile-property: the solver under random valid problems (docs/fuzzing.md, "Solver
# properties"). Two ctest entries: the corpus of past findings and seeds, and a short fresh run
# from a fixed seed. Both carry the label "property"; scripts/sanitize.sh leaves them out of
# its ctest run and runs a few problems of its own.
add_library(prehensile_property STATIC property_checks.cpp problem_generator.cpp)
target_link_libraries(prehensile_property PUBLIC prehensile_core prehensile_test_support
  nlohmann_json::nlohmann_json)
target_include_directories(prehensile_property PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

add_executable(prehensile-property property_runner.cpp)
target_link_libraries(prehensile-property PRIVATE prehensile_property)
target_compile_definitions(prehensile-property PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")

add_executable(property_tests property_test.cpp)
target_link_libraries(property_tests PRIVATE prehensile_property GTest::gtest GTest::gtest_main)
target_compile_definitions(property_tests PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")
gtest_discover_tests(property_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

set(PREHENSILE_PROPERTY_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/../data/property-corpus")
# The short run's size: PREHENSILE_PROPERTY_COUNT problems of PREHENSILE_PROPERTY_STARTS starts
# (measured in docs/fuzzing.md to stay within a few minutes on 2 cores).
set(PREHENSILE_PROPERTY_COUNT 300 CACHE STRING "Problems of the ctest entry property_short")
set(PREHENSILE_PROPERTY_STARTS 1 CACHE STRING "Solver starts per problem of property_short")
add_test(NAME property_corpus
  COMMAND prehensile-property --corpus ${PREHENSILE_PROPERTY_CORPUS}
          --out ${CMAKE_CURRENT_BINARY_DIR}/corpus-out --timeout 300 --quiet)
add_test(NAME property_short
  COMMAND prehensile-property --seed 1 --count ${PREHENSILE_PROPERTY_COUNT}
          --starts ${PREHENSILE_PROPERTY_STARTS} --diagnose-every 5 --determinism-every 10
          --no-shrink --timeout 300 --out ${CMAKE_CURRENT_BINARY_DIR}/short-out --quiet)
set_tests_properties(property_corpus property_short PROPERTIES LABELS property TIMEOUT 1500)
