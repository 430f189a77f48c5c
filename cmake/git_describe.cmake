# Run at build time (src/CMakeLists.txt, target mpsdem_version): writes OUT from IN with
# MPSDEM_GIT_DESCRIBE = `git describe --always --dirty --tags` of SRC, so that run.json and
# --version name the commit the program was built from, not the one CMake was configured at.
# configure_file rewrites OUT only when its text changes: an unchanged tree recompiles nothing.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE MPSDEM_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MPSDEM_GIT_DESCRIBE)
  set(MPSDEM_GIT_DESCRIBE "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
