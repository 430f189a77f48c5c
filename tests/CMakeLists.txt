find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: operators, kernels, neighbour search, parsers. Fast; part of the default suite.
file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(unit_tests ${UNIT_SOURCES})
target_link_libraries(unit_tests PRIVATE mpsdem_lib GTest::gtest_main mpsdem_warnings)
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(unit_tests PRIVATE MPSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(unit_tests PROPERTIES LABELS "unit" ENVIRONMENT "OMP_NUM_THREADS=1" DISCOVERY_TIMEOUT 60)

# Physics tests: whole runs against analytic or measured data.
file(GLOB PHYSICS_SOURCES CONFIGURE_DEPENDS physics/*.cpp)
if(PHYSICS_SOURCES)
  add_executable(physics_tests ${PHYSICS_SOURCES})
  target_link_libraries(physics_tests PRIVATE mpsdem_lib GTest::gtest_main mpsdem_warnings)
  target_include_directories(physics_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(physics_tests PRIVATE MPSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(physics_tests PROPERTIES LABELS "physics" ENVIRONMENT "OMP_NUM_THREADS=1" DISCOVERY_TIMEOUT 60)
endif()

# Command-line behaviour on bad input: every broken case exits non-zero, names the key, leaves
# no run folder.
add_test(NAME cli.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_bad_input.sh $<TARGET_FILE:mpsdem>)
set_tests_properties(cli.bad_input PROPERTIES LABELS "cli")

# Validation tests that miss their targets today (kept with the targets' tolerances): label
# "heavy" (one label: gtest_discover_tests cannot pass a list), out of the default suite;
# scripts/validate runs them.
file(GLOB VALIDATION_SOURCES CONFIGURE_DEPENDS validation/*.cpp)
if(VALIDATION_SOURCES)
  add_executable(validation_tests ${VALIDATION_SOURCES})
  target_link_libraries(validation_tests PRIVATE mpsdem_lib GTest::gtest_main mpsdem_warnings)
  target_include_directories(validation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(validation_tests PRIVATE MPSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(validation_tests PROPERTIES LABELS "heavy" ENVIRONMENT "OMP_NUM_THREADS=1"
    DISCOVERY_TIMEOUT 60)
endif()

# Restart: stopped (after N steps, SIGTERM, SIGKILL) and resumed runs equal the uninterrupted run.
add_test(NAME cli.restart COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart.sh $<TARGET_FILE:mpsdem>
  ${CMAKE_SOURCE_DIR}/cases/heinrich_subaerial/case.toml)
set_tests_properties(cli.restart PROPERTIES LABELS "cli")

# The validation metrics (tools/mpsdem_metrics.py) on synthetic curves with known answers.
add_test(NAME python.metrics COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_metrics.py)
set_tests_properties(python.metrics PROPERTIES LABELS "unit")

# Numerical faults (PPE not converging, a step below dt_min, a particle leaving the domain, a body
# through a wall) stop with their message, exit status 3, a last frame and a checkpoint.
add_test(NAME cli.faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_faults.sh $<TARGET_FILE:mpsdem>)
set_tests_properties(cli.faults PROPERTIES LABELS "cli")
