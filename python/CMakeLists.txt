# The Python module `flowlayer` (doc/python.md): one source file per area of binding. NO_EXTRAS:
# compiled like the libraries (no link-time optimisation, not stripped).
pybind11_add_module(flowlayer_python NO_EXTRAS
  module.cpp
  errors.cpp
  numpy_util.cpp
  frames.cpp
  options.cpp
  layer.cpp
  regime.cpp
  kpi.cpp
  run.cpp
)
set_target_properties(flowlayer_python PROPERTIES OUTPUT_NAME flowlayer LIBRARY_OUTPUT_DIRECTORY
                                                  ${CMAKE_CURRENT_BINARY_DIR}/module)
target_include_directories(flowlayer_python PRIVATE ${PROJECT_SOURCE_DIR})
# A shared object links position-independent code only: the libraries the module links are
# compiled -fPIC (for the CLI and the tests too, one build of each), without semantic
# interposition so that the compiler still inlines a library's functions into each other as
# in an executable. Their symbols stay inside the module.
set(flowlayer_python_libs flowlayer_cli flowlayer_sim flowlayer_setup flowlayer_kpi flowlayer_analysis flowlayer_io
  flowlayer_frame flowlayer_dem)
set_target_properties(${flowlayer_python_libs} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib IN LISTS flowlayer_python_libs)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
target_link_options(flowlayer_python PRIVATE -Wl,--exclude-libs,ALL)
target_link_libraries(flowlayer_python PRIVATE ${flowlayer_python_libs} fmt::fmt flowlayer_warnings)
install(TARGETS flowlayer_python LIBRARY DESTINATION ${FLOWLAYER_PYTHON_INSTALL_DIR} COMPONENT python)

if(FLOWLAYER_BUILD_TESTS)
  # pytest against the built module and the built CLI; exit 5 (no tests collected) fails.
  add_test(NAME python.pytest
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/module
            FLOWLAYER_EXE=$<TARGET_FILE:flowlayer> FLOWLAYER_SOURCE_DIR=${PROJECT_SOURCE_DIR} OMP_WAIT_POLICY=passive
            ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 120)
endif()
