# What `cmake --install` puts under the prefix: headers, the shared core and renderer, the
# programs, the plugins (their own rules, cmake/PrehensilePlugin.cmake), the data, and the
# package config through which find_package(Prehensile) gives Prehensile::core and
# Prehensile::render.
include(CMakePackageConfigHelpers)

install(DIRECTORY "${PROJECT_SOURCE_DIR}/core/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
set(prehensile_export_targets prehensile_core)
if(TARGET prehensile_render)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/render/include/"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  list(APPEND prehensile_export_targets prehensile_render)
endif()
# The CLI is exported too (Prehensile::cli): a plugin's build runs its plugin-info command.
set_target_properties(prehensile-cli PROPERTIES EXPORT_NAME cli)
list(APPEND prehensile_export_targets prehensile-cli)
install(TARGETS ${prehensile_export_targets} EXPORT PrehensileTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
if(TARGET prehensile)
  install(TARGETS prehensile RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()

install(DIRECTORY "${PROJECT_SOURCE_DIR}/hands" "${PROJECT_SOURCE_DIR}/objects"
        DESTINATION "${PREHENSILE_INSTALL_DATADIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/resources/problems" "${PROJECT_SOURCE_DIR}/resources/shaders"
        DESTINATION "${PREHENSILE_INSTALL_DATADIR}/resources")

install(EXPORT PrehensileTargets NAMESPACE Prehensile:: DESTINATION "${PREHENSILE_INSTALL_CMAKEDIR}")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/PrehensileConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/PrehensileConfig.cmake"
  INSTALL_DESTINATION "${PREHENSILE_INSTALL_CMAKEDIR}"
  PATH_VARS PREHENSILE_INSTALL_DATADIR PREHENSILE_INSTALL_PLUGINDIR)
# The plugin ABI tag compares compiler versions, so a plugin must match the host exactly in
# major.minor; SameMinorVersion says so to find_package.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/PrehensileConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/PrehensileConfig.cmake"
              "${PROJECT_BINARY_DIR}/PrehensileConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/PrehensilePlugin.cmake"
        DESTINATION "${PREHENSILE_INSTALL_CMAKEDIR}")

# `cpack -G DEB --config build/CPackConfig.cmake`: the same tree as a Debian package under
# /usr, its library dependencies found by dpkg-shlibdeps.
set(CPACK_PACKAGE_NAME prehensile)
set(CPACK_PACKAGE_VENDOR "Prehensile")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Kinestatic robotic grasp synthesis: library, CLI, workbench")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "Prehensile developers")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
