# Writes OUT (a header defining APVERIFY_GIT_COMMIT) from the source tree's
# git state at build time: the short commit, "-dirty" if tracked files differ
# from it, "unknown" outside a git checkout. The file is replaced only when
# its text changes, so provenance.cc recompiles only then.
set(commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  # Only the project's own checkout counts, not a repository around it.
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel
    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE top
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc_top)
  get_filename_component(top "${top}" REALPATH)
  get_filename_component(src "${SOURCE_DIR}" REALPATH)
  set(head "")
  if(rc_top EQUAL 0 AND top STREQUAL src)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
      WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE head
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  endif()
  if(head)
    set(commit "${head}")
    # --no-optional-locks: a build beside a `git commit` must not take the
    # index lock.
    execute_process(COMMAND ${GIT_EXECUTABLE} --no-optional-locks status --porcelain
      --untracked-files=no
      WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE changes
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0 OR changes)
      set(commit "${commit}-dirty")
    endif()
  endif()
endif()
set(text "// Written by reports/git_commit.cmake at build time.\n#define APVERIFY_GIT_COMMIT \"${commit}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
