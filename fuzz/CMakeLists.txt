# libFuzzer targets, one per input parser (docs/fuzzing.md). Built only with
# PREHENSILE_BUILD_FUZZ=ON, which also instruments prehensile_core (fuzz_flags.cmake).

add_library(prehensile_fuzz_support STATIC fuzz_support.cpp hand_checks.cpp)
target_link_libraries(prehensile_fuzz_support PUBLIC prehensile_core)
target_include_directories(prehensile_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(prehensile_fuzz_support PUBLIC
  PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")

set(PREHENSILE_FUZZ_TARGETS)
function(prehensile_add_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  # The internal headers (urdf_loader.hpp, json_helpers.hpp) are what some targets drive.
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_link_libraries(fuzz_${name} PRIVATE prehensile_fuzz_support nlohmann_json::nlohmann_json)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(PREHENSILE_FUZZ_TARGETS ${PREHENSILE_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

prehensile_add_fuzz_target(problem)
prehensile_add_fuzz_target(hand_sidecar)
prehensile_add_fuzz_target(hand_urdf)
prehensile_add_fuzz_target(solution)
prehensile_add_fuzz_target(mesh)

# The workbench's session reader, compiled from app/gui/src without the rest of the GUI: it
# needs Qt Core only (QSaveFile in the writer).
find_package(Qt6 6.4 QUIET COMPONENTS Core)
if(Qt6Core_FOUND)
  prehensile_add_fuzz_target(session ${PROJECT_SOURCE_DIR}/app/gui/src/session.cpp)
  target_include_directories(fuzz_session PRIVATE ${PROJECT_SOURCE_DIR}/app/gui/src)
  target_link_libraries(fuzz_session PRIVATE Qt6::Core)
else()
  message(STATUS "Qt6 Core not found: no fuzz_session target")
endif()

# `cmake --build build-fuzz --target fuzz` builds every target.
add_custom_target(fuzz DEPENDS ${PREHENSILE_FUZZ_TARGETS})
