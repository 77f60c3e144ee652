# prehensile-bench: a timed command that prints its figures (see README, "Benchmarks").
add_executable(prehensile-bench solver_benchmark.cpp)
target_link_libraries(prehensile-bench PRIVATE prehensile_core)
target_compile_definitions(prehensile-bench PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")
