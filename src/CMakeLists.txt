# mpsdem/version.hpp: the version and the git commit, refreshed at every build (cmake/git_describe.cmake).
set(MPSDEM_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/mpsdem/version.hpp)
add_custom_target(mpsdem_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/mpsdem/version.hpp.in
          -DOUT=${MPSDEM_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/git_describe.cmake
  BYPRODUCTS ${MPSDEM_VERSION_HEADER}
  COMMENT "" VERBATIM)

file(GLOB_RECURSE MPSDEM_SOURCES CONFIGURE_DEPENDS mpsdem/*.cpp)
add_library(mpsdem_lib STATIC ${MPSDEM_SOURCES})
target_include_directories(mpsdem_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mpsdem_lib PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX PRIVATE mpsdem_warnings)
set_target_properties(mpsdem_lib PROPERTIES OUTPUT_NAME mpsdem)
add_dependencies(mpsdem_lib mpsdem_version)

# hypre (BoomerAMG) for the "amg-cg" pressure solver, when available (Debian: libhypre-dev).
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY HYPRE)
find_package(MPI COMPONENTS CXX QUIET)
if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPI_CXX_FOUND)
  message(STATUS "hypre found: ${HYPRE_LIBRARY} (amg-cg pressure solver enabled)")
  target_include_directories(mpsdem_lib SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(mpsdem_lib PUBLIC ${HYPRE_LIBRARY} MPI::MPI_CXX)
  target_compile_definitions(mpsdem_lib PUBLIC MPSDEM_HAVE_HYPRE)
else()
  message(STATUS "hypre not found: the amg-cg pressure solver is not built")
endif()
