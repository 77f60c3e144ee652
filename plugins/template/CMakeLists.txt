# A hand plugin, buildable two ways:
#  - inside a Prehensile build: add_subdirectory(path/to/this/folder);
#  - on its own: cmake -S . -B build -DPREHENSILE_SOURCE_DIR=/path/to/prehensile
#    (builds the core from that checkout, with the same compiler, so the ABI tag matches).
# Then point the program at the plugin's folder: prehensile-cli hands --plugin-path build
cmake_minimum_required(VERSION 3.25)
project(my_hand_plugin LANGUAGES CXX)

if(NOT COMMAND prehensile_add_hand_plugin)
  set(PREHENSILE_SOURCE_DIR "" CACHE PATH "A Prehensile source checkout")
  if(NOT EXISTS "${PREHENSILE_SOURCE_DIR}/plugins/CMakeLists.txt")
    message(FATAL_ERROR "Set PREHENSILE_SOURCE_DIR to a Prehensile checkout")
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(PREHENSILE_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(PREHENSILE_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  set(PREHENSILE_BUILD_GUI OFF CACHE BOOL "" FORCE)
  set(PREHENSILE_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}")
  add_subdirectory("${PREHENSILE_SOURCE_DIR}" prehensile EXCLUDE_FROM_ALL)
endif()

prehensile_add_hand_plugin(my_hand_plugin SOURCES my_hand_plugin.cpp)
target_compile_definitions(my_hand_plugin PRIVATE
  MY_HAND_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/hand")
