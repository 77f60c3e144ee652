# A hand plugin, buildable two ways:
#  - inside a Prehensile build: add_subdirectory(path/to/this/folder);
#  - on its own, against an installed Prehensile:
#      cmake -S . -B build -DCMAKE_PREFIX_PATH=/prehensile/prefix && cmake --build build
#    (use the compiler Prehensile was built with, or the host rejects the plugin's ABI tag).
# Then point the program at the plugin's folder: prehensile-cli hands --plugin-path build
cmake_minimum_required(VERSION 3.25)
project(my_hand_plugin LANGUAGES CXX)

if(NOT COMMAND prehensile_add_hand_plugin)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  include(GNUInstallDirs)
  find_package(Prehensile 0.1 REQUIRED)
endif()

prehensile_add_hand_plugin(my_hand_plugin SOURCES my_hand_plugin.cpp)
target_compile_definitions(my_hand_plugin PRIVATE
  MY_HAND_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/hand")
