# Writes the build-information source (OUT) from its template (IN) at build time, so the commit
# it names is the one the build is made from, not the one the build tree was configured at:
#
#   cmake -DSOURCE_DIR=... -DIN=... -DOUT=... -DVERSION=... -DNATIVE=ON|OFF -DFLAGS=...
#         -DAVX2_FLAGS=... -DCOMPILER=... -P build_info.cmake
#
# The commit is `git rev-parse --short=12 HEAD` of SOURCE_DIR with "-dirty" appended when tracked
# files differ from it; "unknown" when SOURCE_DIR is not the top of a git work tree (a source
# tarball, or one unpacked inside another repository) or git is missing. OUT is rewritten only
# when its text changes, so an unchanged commit recompiles nothing.
set(FLOWLAYER_COMMIT "unknown")
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --show-toplevel OUTPUT_VARIABLE top
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(rc EQUAL 0)
  file(REAL_PATH "${SOURCE_DIR}" source_real)
  file(REAL_PATH "${top}" top_real)
endif()
if(rc EQUAL 0 AND source_real STREQUAL top_real)
  execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD OUTPUT_VARIABLE commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND NOT commit STREQUAL "")
    set(FLOWLAYER_COMMIT "${commit}")
    execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0 AND NOT changes STREQUAL "")
      string(APPEND FLOWLAYER_COMMIT "-dirty")
    endif()
  endif()
endif()

# C++ string literals of the configure-time values.
foreach(v VERSION FLAGS AVX2_FLAGS COMPILER)
  string(REPLACE "\\" "\\\\" text "${${v}}")
  string(REPLACE "\"" "\\\"" text "${text}")
  string(REPLACE ";" " " text "${text}")
  string(STRIP "${text}" text)
  set(FLOWLAYER_${v} "${text}")
endforeach()
if(NATIVE)
  set(FLOWLAYER_NATIVE_VALUE true)
else()
  set(FLOWLAYER_NATIVE_VALUE false)
endif()
configure_file("${IN}" "${OUT}" @ONLY)
