# prehensile_core: model, kinematics, objects, contacts, problem, solver, clearance, I/O.
# No Qt, no OpenGL. Eigen is public; FCL, NLopt, urdfdom and JSON stay private.
file(GLOB_RECURSE PREHENSILE_CORE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(prehensile_core STATIC ${PREHENSILE_CORE_SOURCES})
add_library(Prehensile::core ALIAS prehensile_core)
target_include_directories(prehensile_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(prehensile_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE NLopt::nlopt urdfdom::urdfdom_model fcl nlohmann_json::nlohmann_json assimp::assimp
          Qhull::qhull_r ${CMAKE_DL_LIBS})
set_target_properties(prehensile_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(prehensile_core PRIVATE
  PREHENSILE_DATA_DIR="${PREHENSILE_DATA_DIR}")
