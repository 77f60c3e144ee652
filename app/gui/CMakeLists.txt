# prehensile: the Qt 6 Widgets workbench. The widgets live in a static library so that the
# GUI tests (tests/gui) and the view benchmark (bench/) use the same classes the application
# shows.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Concurrent)

add_library(prehensile_gui STATIC
  src/autosave.cpp
  src/hand_catalog.cpp
  src/mesh_object.cpp
  src/picking.cpp
  src/session.cpp
  src/solve_controller.cpp
  src/grasp_view.cpp
  src/problem_panel.cpp
  src/results_panel.cpp
  src/main_window.cpp)
set_target_properties(prehensile_gui PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(prehensile_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(prehensile_gui
  PUBLIC prehensile_core prehensile_render Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  PRIVATE Qt6::Concurrent nlohmann_json::nlohmann_json)
target_compile_definitions(prehensile_gui PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PREHENSILE_VERSION="${PROJECT_VERSION}")

add_executable(prehensile main.cpp)
target_link_libraries(prehensile PRIVATE prehensile_gui)
target_compile_definitions(prehensile PRIVATE PREHENSILE_VERSION="${PROJECT_VERSION}")
# The hand plugins the workbench lists: built with it, so a fresh build shows them.
foreach(plugin prehensile_hand_barrett_bh prehensile_hand_planar_two_finger
               prehensile_hand_schunk_sah)
  if(TARGET ${plugin})
    add_dependencies(prehensile ${plugin})
  endif()
endforeach()
