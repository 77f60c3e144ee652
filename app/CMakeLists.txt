# prehensile-cli: the headless command. Links core only (no Qt GUI library).
add_executable(prehensile-cli cli/main.cpp)
target_link_libraries(prehensile-cli PRIVATE prehensile_core)
target_compile_definitions(prehensile-cli PRIVATE PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}"
  PREHENSILE_VERSION="${PROJECT_VERSION}")
