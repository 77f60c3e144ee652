# The Python module `prehensile` (pybind11). Built into build/python, beside its type stub,
# so `PYTHONPATH=build/python python3 -c "import prehensile"` works from a build; installed
# to <prefix>/lib/python3/dist-packages (Debian's layout for system packages).
# NO_EXTRAS: no link-time optimisation, whose serial LTRANS step only slows the build.
pybind11_add_module(prehensile_python MODULE NO_EXTRAS prehensile_module.cpp)
set_target_properties(prehensile_python PROPERTIES
  OUTPUT_NAME prehensile
  LIBRARY_OUTPUT_DIRECTORY "${PREHENSILE_PYTHON_BUILD_DIR}"
  # dist-packages -> python3 -> lib, where the core is installed.
  INSTALL_RPATH "$ORIGIN/${PREHENSILE_PYTHON_TO_LIB}")
target_link_libraries(prehensile_python PRIVATE prehensile_core)
target_compile_definitions(prehensile_python PRIVATE PREHENSILE_VERSION="${PROJECT_VERSION}")
if(TARGET prehensile_render)
  target_link_libraries(prehensile_python PRIVATE prehensile_render)
  target_compile_definitions(prehensile_python PRIVATE PREHENSILE_HAS_RENDER=1)
endif()
configure_file(prehensile.pyi "${PREHENSILE_PYTHON_BUILD_DIR}/prehensile.pyi" COPYONLY)
install(TARGETS prehensile_python LIBRARY DESTINATION "${PREHENSILE_INSTALL_PYTHONDIR}")
install(FILES prehensile.pyi DESTINATION "${PREHENSILE_INSTALL_PYTHONDIR}")

if(PREHENSILE_BUILD_TESTS)
  # Run with the interpreter the module was built for, on the module in the build.
  foreach(test module cli_parity interrupt dataset)
    add_test(NAME python_${test}
      COMMAND "${Python_EXECUTABLE}" -m unittest -v test_${test}
      WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties(python_${test} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PREHENSILE_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;PREHENSILE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PREHENSILE_CLI=$<TARGET_FILE:prehensile-cli>")
  endforeach()
endif()
