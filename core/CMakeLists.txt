# prehensile_core: model, kinematics, objects, contacts, problem, solver, clearance, I/O.
# No Qt, no OpenGL. Eigen is public; FCL, NLopt, urdfdom and JSON stay private.
# A shared library, so that the host and every hand plugin use one copy of it.
file(GLOB_RECURSE PREHENSILE_CORE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(prehensile_core SHARED ${PREHENSILE_CORE_SOURCES})
add_library(Prehensile::core ALIAS prehensile_core)
target_include_directories(prehensile_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(prehensile_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE NLopt::nlopt urdfdom::urdfdom_model fcl nlohmann_json::nlohmann_json assimp::assimp
          Qhull::qhull_r ${CMAKE_DL_LIBS})
set_target_properties(prehensile_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  # No <target>_EXPORTS macro: nothing uses it, and leaving the compile line as it was keeps
  # the objects shared with static builds of the same sources.
  DEFINE_SYMBOL ""
  LIBRARY_OUTPUT_DIRECTORY "${PREHENSILE_LIBRARY_BUILD_DIR}")
target_compile_definitions(prehensile_core PRIVATE
  PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")
# Only the registry's source needs the relative data folder, so the rest does not rebuild.
set_property(SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/src/plugin/hand_registry.cpp" APPEND PROPERTY
  COMPILE_DEFINITIONS "PREHENSILE_LIB_TO_DATA=\"${PREHENSILE_LIB_TO_DATA}\"")
