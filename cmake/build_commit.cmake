# Run at every build (lib/CMakeLists.txt, target polydem_build_commit):
# writes OUT, a C++ source that returns the source tree's git commit
# (`git describe --always --dirty`), rewriting it only when the commit
# changed so that an unchanged tree rebuilds nothing.
#   cmake -DSOURCE_DIR=... -DOUT=... -P build_commit.cmake
set(commit "")
find_program(GIT git)
if(GIT AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE commit ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    set(commit "")
  endif()
endif()
if(commit STREQUAL "")
  set(commit "unknown (not built from a git checkout)")
endif()
set(text "// Generated at build time by cmake/build_commit.cmake: do not edit.\nnamespace polydem::detail {\nconst char* build_commit() { return \"${commit}\"; }\n}  // namespace polydem::detail\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
