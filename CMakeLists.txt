cmake_minimum_required(VERSION 3.25)
project(Prehensile VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "Build in a separate directory: cmake -S . -B build")
endif()

option(PREHENSILE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PREHENSILE_BUILD_BENCH "Build the benchmarks" ON)
option(PREHENSILE_BUILD_GUI "Build the Qt workbench (prehensile)" ON)
option(PREHENSILE_WERROR "Treat warnings as errors" OFF)
# The Python module (python/): on where pybind11 and the Python headers are found.
set(PREHENSILE_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE PREHENSILE_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(PREHENSILE_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only, see docs/fuzzing.md)" OFF)
# address (or ON): AddressSanitizer + UndefinedBehaviorSanitizer; thread: ThreadSanitizer.
set(PREHENSILE_SANITIZE OFF CACHE STRING "Sanitizer build: OFF, address or thread")
set_property(CACHE PREHENSILE_SANITIZE PROPERTY STRINGS OFF address thread)

add_compile_options(-Wall -Wextra -Wpedantic)
if(PREHENSILE_WERROR)
  add_compile_options(-Werror)
endif()
if(PREHENSILE_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(PREHENSILE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PREHENSILE_BUILD_FUZZ)
  include(fuzz/fuzz_flags.cmake)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(Qhull REQUIRED)
find_package(Threads REQUIRED)

# Where the shipped data (hands, objects, problems) lives in this checkout. Programs look for
# their data relative to the core library first (the installed layout below) and fall back to
# this folder only when that is absent, so a build runs from build/ and an install anywhere.
set(PREHENSILE_DATA_DIR "${CMAKE_SOURCE_DIR}")

# The installed layout: <prefix>/lib/libprehensile_core.so, <prefix>/lib/prehensile/plugins,
# <prefix>/share/prehensile/{hands,objects,resources}. The build mirrors the library part
# (build/lib), so the core finds plugins the same way in both.
include(GNUInstallDirs)
set(PREHENSILE_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/prehensile")
set(PREHENSILE_INSTALL_PLUGINDIR "${CMAKE_INSTALL_LIBDIR}/prehensile/plugins")
set(PREHENSILE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/Prehensile")
file(RELATIVE_PATH PREHENSILE_LIB_TO_DATA "/prefix/${CMAKE_INSTALL_LIBDIR}"
     "/prefix/${PREHENSILE_INSTALL_DATADIR}")
file(RELATIVE_PATH PREHENSILE_BIN_TO_LIB "/prefix/${CMAKE_INSTALL_BINDIR}"
     "/prefix/${CMAKE_INSTALL_LIBDIR}")
set(PREHENSILE_LIBRARY_BUILD_DIR "${CMAKE_BINARY_DIR}/lib")
# Installed executables find the shared core beside them, wherever the prefix is moved.
set(CMAKE_INSTALL_RPATH "$ORIGIN/${PREHENSILE_BIN_TO_LIB}")

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(plugins)
add_subdirectory(app)

include(cmake/install.cmake)

if(PREHENSILE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
# A sanitized module would need the sanitizer runtime preloaded into the interpreter.
if(PREHENSILE_BUILD_PYTHON STREQUAL "AUTO" AND (PREHENSILE_SANITIZE OR PREHENSILE_BUILD_FUZZ))
  message(STATUS "Python module: off in sanitizer and fuzz builds")
elseif(PREHENSILE_BUILD_PYTHON)
  # The system interpreter, whose numpy and headers match the packages the build uses, before
  # whatever python3 comes first on PATH (a version manager's shim, a virtualenv).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(python_required)
  if(PREHENSILE_BUILD_PYTHON STREQUAL "ON")
    set(python_required REQUIRED)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module ${python_required})
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG ${python_required})
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(PREHENSILE_PYTHON_BUILD_DIR "${CMAKE_BINARY_DIR}/python")
    set(PREHENSILE_INSTALL_PYTHONDIR "lib/python3/dist-packages")
    file(RELATIVE_PATH PREHENSILE_PYTHON_TO_LIB "/prefix/${PREHENSILE_INSTALL_PYTHONDIR}"
         "/prefix/${CMAKE_INSTALL_LIBDIR}")
    add_subdirectory(python)
  else()
    message(STATUS "Python module: off (needs pybind11-dev and python3-dev)")
  endif()
endif()
if(PREHENSILE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PREHENSILE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
