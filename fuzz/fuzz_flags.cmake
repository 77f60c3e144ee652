# Included by the top-level CMakeLists.txt before any target exists, when PREHENSILE_BUILD_FUZZ
# is ON: everything compiled in this build gets libFuzzer's coverage instrumentation plus
# AddressSanitizer and UndefinedBehaviorSanitizer. The fuzz targets add -fsanitize=fuzzer
# (libFuzzer's main) themselves, in fuzz/CMakeLists.txt.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PREHENSILE_BUILD_FUZZ needs clang for libFuzzer (got "
    "${CMAKE_CXX_COMPILER_ID}): configure with CC=clang CXX=clang++, or run scripts/fuzz.sh")
endif()
if(PREHENSILE_SANITIZE)
  message(FATAL_ERROR "PREHENSILE_BUILD_FUZZ brings its own sanitizers; leave PREHENSILE_SANITIZE OFF")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
