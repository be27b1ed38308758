# The Python module `flowlayer` (python/, doc/python.md): on by default when pybind11 and the
# Python 3 development files are found, with a status line saying why when it is skipped.
#
# The interpreter: Python3_EXECUTABLE if given, else Debian's /usr/bin/python3 when it exists
# (a python3 earlier on PATH, e.g. a pyenv shim, may lack numpy), else FindPython's choice.
# A module is a shared object: the libraries it links are compiled position-independent
# (python/CMakeLists.txt).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the flowlayer module")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 QUIET CONFIG)
endif()
set(flowlayer_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(flowlayer_python_default ON)
endif()
option(FLOWLAYER_PYTHON "Build the Python module flowlayer (pybind11)" ${flowlayer_python_default})

if(FLOWLAYER_PYTHON)
  flowlayer_require(Python3_FOUND python3-dev "the Python 3 development files (FLOWLAYER_PYTHON)")
  flowlayer_require(pybind11_FOUND pybind11-dev "pybind11 (FLOWLAYER_PYTHON)")
  # Where `cmake --install` puts the module, relative to the prefix: the interpreter's own
  # scheme (Debian's python3 reads PREFIX/lib/python3.X/dist-packages, others site-packages).
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sysconfig as s; n = 'posix_local' if s.get_default_scheme() == 'posix_local' else 'posix_prefix'; print(s.get_path('platlib', n, vars={'platbase': '', 'base': ''}).lstrip('/').removeprefix('local/'))"
    OUTPUT_VARIABLE flowlayer_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE flowlayer_python_rc)
  if(NOT flowlayer_python_rc EQUAL 0 OR flowlayer_python_dir STREQUAL "")
    set(flowlayer_python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(FLOWLAYER_PYTHON_INSTALL_DIR "${flowlayer_python_dir}" CACHE STRING
      "Where cmake --install puts the Python module (relative to CMAKE_INSTALL_PREFIX, or absolute)")
  message(STATUS "flowlayer: Python module with ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 "
                 "${pybind11_VERSION}); installs into ${FLOWLAYER_PYTHON_INSTALL_DIR}")
elseif(NOT Python3_FOUND)
  message(STATUS "flowlayer: Python module skipped: no Python 3 interpreter with development files "
                 "(Debian: apt-get install python3-dev pybind11-dev python3-numpy)")
elseif(NOT pybind11_FOUND)
  message(STATUS "flowlayer: Python module skipped: pybind11 not found (Debian: apt-get install pybind11-dev)")
else()
  message(STATUS "flowlayer: Python module off (FLOWLAYER_PYTHON=OFF)")
endif()
