# Writes OUTPUT from TEMPLATE with the source revision of SOURCE_DIR (cmake -P, at every build):
# `git describe --always --dirty` when SOURCE_DIR is the top of a git checkout, "unknown"
# otherwise (an sdist, a tarball, or a source tree unpacked inside some other repository).
# configure_file rewrites OUTPUT only when the text changes, so an unchanged revision compiles
# nothing. --no-optional-locks: a build must not take the index lock a user's git may hold.
set(SOFTPLAN_REVISION unknown)
find_program(_git git)
if(_git)
  execute_process(COMMAND ${_git} --no-optional-locks -C ${SOURCE_DIR} rev-parse --show-toplevel
    OUTPUT_VARIABLE _top OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  file(REAL_PATH "${SOURCE_DIR}" _source)
  if(_rc EQUAL 0)
    file(REAL_PATH "${_top}" _top)
  endif()
  if(_rc EQUAL 0 AND _top STREQUAL _source)
    execute_process(COMMAND ${_git} --no-optional-locks -C ${SOURCE_DIR} describe --always --dirty
      OUTPUT_VARIABLE _describe OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
    if(_rc EQUAL 0 AND _describe MATCHES "^[A-Za-z0-9._/+-]+$")
      set(SOFTPLAN_REVISION "${_describe}")
    endif()
  endif()
endif()
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
