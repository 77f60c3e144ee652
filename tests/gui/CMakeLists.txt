# gui_tests: Qt Test cases driving the workbench's own widgets, and the real `prehensile`
# executable for the autosave test. QOpenGLWidget needs a real X server (the offscreen
# platform cannot make its context), so the test wraps itself in xvfb-run, and reports
# "skipped" (77) on machines without it.
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
add_executable(gui_tests gui_tests.cpp)
set_target_properties(gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_tests PRIVATE prehensile_gui Qt6::Test nlohmann_json::nlohmann_json)
# support/result_fields.hpp, the field-by-field comparison the core tests use too.
target_include_directories(gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(gui_tests PRIVATE
  PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  GUI_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  GUI_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
# Sanitizer builds run at -O1: its rounding takes some starts of a solve on other paths, so
# their results, and the golden screenshot, are the release build's to compare.
if(PREHENSILE_SANITIZE)
  target_compile_definitions(gui_tests PRIVATE PREHENSILE_SANITIZED_BUILD=1)
endif()
if(TARGET prehensile)
  add_dependencies(gui_tests prehensile)
  target_compile_definitions(gui_tests PRIVATE PREHENSILE_GUI_EXE="$<TARGET_FILE:prehensile>")
endif()
add_test(NAME gui_tests
  COMMAND sh -c "command -v xvfb-run >/dev/null 2>&1 || { echo 'gui_tests skipped: xvfb-run not found (apt-get install xvfb xauth)'; exit 77; }; exec xvfb-run -a -s '-screen 0 1280x1024x24' \"$0\"" $<TARGET_FILE:gui_tests>)
set_tests_properties(gui_tests PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
  ENVIRONMENT "QT_QPA_PLATFORM=xcb")
