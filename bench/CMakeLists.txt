# prehensile-bench: a timed command that prints its figures (see README, "Benchmarks").
add_executable(prehensile-bench solver_benchmark.cpp)
target_link_libraries(prehensile-bench PRIVATE prehensile_core nlohmann_json::nlohmann_json)
target_compile_definitions(prehensile-bench PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")

# prehensile-view-bench: frame time of the workbench's 3D view on a 100k-triangle mesh
# (docs/workbench.md, "The 3D view"). Needs the GUI library.
if(TARGET prehensile_gui)
  add_executable(prehensile-view-bench view_benchmark.cpp)
  target_link_libraries(prehensile-view-bench PRIVATE prehensile_gui)
endif()
