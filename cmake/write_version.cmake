# Runs at every build (not only at configure time), so the commit in output files is current.
# configure_file leaves the header untouched when nothing changed, so nothing recompiles then.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE FLUIDBED_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FLUIDBED_GIT_COMMIT)
  set(FLUIDBED_GIT_COMMIT "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE FLUIDBED_GIT_DIRTY
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(FLUIDBED_GIT_DIRTY)
  set(FLUIDBED_GIT_COMMIT "${FLUIDBED_GIT_COMMIT}-modified")
endif()
configure_file(${SOURCE_DIR}/cmake/version.hpp.in ${OUTPUT_FILE} @ONLY)
