# One way to add a GoogleTest executable and register its tests with ctest.
#
#   flowlayer_add_gtest(NAME <exe> [PREFIX <ctest prefix>] SOURCES <file>... [LIBS <lib>...]
#                       [DISCOVERY_TIMEOUT <s>] [ENVIRONMENT <VAR=value>...] [NO_PRETTY_VALUES])
#
# Builds <exe> from SOURCES (paths relative to the calling directory; a missing file is a
# configure error), links LIBS then GTest::gtest_main and flowlayer_warnings, and discovers its
# tests after the build (gtest_discover_tests) as "<PREFIX><Suite>.<Test>". ENVIRONMENT is set
# on every discovered test. NO_PRETTY_VALUES keeps parameterised tests under their generated
# names, without the printed parameter value. Anything else a test needs (compile definitions,
# include directories, dependencies) is added to the target <exe> after the call.
include(GoogleTest)

function(flowlayer_add_gtest)
  cmake_parse_arguments(PARSE_ARGV 0 arg "NO_PRETTY_VALUES" "NAME;PREFIX;DISCOVERY_TIMEOUT" "SOURCES;LIBS;ENVIRONMENT")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "flowlayer_add_gtest: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_NAME OR NOT arg_SOURCES)
    message(FATAL_ERROR "flowlayer_add_gtest: NAME and SOURCES are required")
  endif()

  add_executable(${arg_NAME} ${arg_SOURCES})
  target_link_libraries(${arg_NAME} PRIVATE ${arg_LIBS} GTest::gtest_main flowlayer_warnings)

  set(discover_args)
  if(arg_PREFIX)
    list(APPEND discover_args TEST_PREFIX "${arg_PREFIX}")
  endif()
  if(arg_DISCOVERY_TIMEOUT)
    list(APPEND discover_args DISCOVERY_TIMEOUT ${arg_DISCOVERY_TIMEOUT})
  endif()
  if(arg_NO_PRETTY_VALUES)
    list(APPEND discover_args NO_PRETTY_VALUES)
  endif()
  if(arg_ENVIRONMENT)
    list(APPEND discover_args PROPERTIES ENVIRONMENT "${arg_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${arg_NAME} ${discover_args})
endfunction()
