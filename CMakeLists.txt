cmake_minimum_required(VERSION 3.25)
project(flowlayer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLOWLAYER_WERROR "Treat warnings as errors" OFF)
option(FLOWLAYER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLOWLAYER_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FLOWLAYER_LONG_TESTS "Register the long tests (ctest label long): the full hidden-effect set of diagnose, kill -9 at hundreds of points" OFF)
option(FLOWLAYER_NATIVE "Compile for this machine's CPU (-march=native): ~11 % faster DEM, results not bit-identical to the portable build" OFF)
set(FLOWLAYER_SANITIZE "" CACHE STRING "Build with these sanitizers, e.g. 'address,undefined' (doc/reliability.md)")
option(FLOWLAYER_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; adds address,undefined; doc/reliability.md)" OFF)

# A missing dependency stops the configure step and names the Debian package to install.
macro(flowlayer_require found pkg what)
  if(NOT ${found})
    message(FATAL_ERROR "flowlayer needs ${what}: install the Debian package '${pkg}' (sudo apt-get install ${pkg})")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
flowlayer_require(Eigen3_FOUND libeigen3-dev "Eigen 3.4")
find_package(HDF5 QUIET COMPONENTS C)
flowlayer_require(HDF5_FOUND libhdf5-dev "HDF5 (C library)")
find_package(ZLIB QUIET)
flowlayer_require(ZLIB_FOUND zlib1g-dev "zlib")
find_package(CLI11 QUIET CONFIG)
flowlayer_require(CLI11_FOUND libcli11-dev "CLI11")
find_package(fmt QUIET CONFIG)
flowlayer_require(fmt_FOUND libfmt-dev "fmt")
find_package(tomlplusplus QUIET CONFIG)
if(NOT tomlplusplus_FOUND)
  find_path(TOMLPP_INCLUDE toml++/toml.h)
  if(TOMLPP_INCLUDE)
    add_library(tomlplusplus_tomlplusplus INTERFACE)
    target_include_directories(tomlplusplus_tomlplusplus INTERFACE ${TOMLPP_INCLUDE})
    add_library(tomlplusplus::tomlplusplus ALIAS tomlplusplus_tomlplusplus)
    set(tomlplusplus_FOUND TRUE)
  endif()
endif()
flowlayer_require(tomlplusplus_FOUND libtomlplusplus-dev "toml++")
find_package(nlohmann_json 3 QUIET CONFIG)
flowlayer_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")
find_package(OpenMP QUIET COMPONENTS CXX)
flowlayer_require(OpenMP_CXX_FOUND libgomp1 "OpenMP (ships with g++)")

# sqrt and friends without the errno branch: identical results (no code reads errno), and the
# compiler inlines them in the force kernels (doc/performance.md).
add_compile_options(-fno-math-errno)
if(FLOWLAYER_NATIVE)
  # FMA contraction and AVX change the last bits of the results (doc/performance.md, session 5).
  add_compile_options(-march=native)
  # (the AVX2 pair kernel keeps its no-FMA flags, so it no longer matches the scalar kernel bit
  # for bit in this build: tests/dem/test_simd_kernel.cpp skips)
  add_compile_definitions(FLOWLAYER_NATIVE_BUILD)
endif()

# Sanitizers for every target (compile and link). The fuzz build instruments all code for
# libFuzzer's coverage and checks it with ASan and UBSan; its harnesses add the fuzzer main.
if(FLOWLAYER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLOWLAYER_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang (Debian: apt-get install clang libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  if(NOT FLOWLAYER_SANITIZE)
    set(FLOWLAYER_SANITIZE "address,undefined")
  endif()
endif()
if(FLOWLAYER_SANITIZE)
  add_compile_options(-fsanitize=${FLOWLAYER_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FLOWLAYER_SANITIZE})
endif()

add_library(flowlayer_warnings INTERFACE)
target_compile_options(flowlayer_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14)
  # GCC 12/13 report false -Wrestrict positives inside libstdc++ for "literal" + std::string
  # at -O2/-O3 (GCC bug 105329); the code is fine.
  target_compile_options(flowlayer_warnings INTERFACE -Wno-restrict)
endif()
if(FLOWLAYER_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # With -fsanitize=address GCC 12 reports false -Wmaybe-uninitialized positives inside
  # libstdc++ (<regex>, std::function); the sanitizers themselves check the real thing.
  target_compile_options(flowlayer_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
if(FLOWLAYER_WERROR)
  target_compile_options(flowlayer_warnings INTERFACE -Werror)
endif()

include(cmake/FlowlayerPython.cmake)
# The AVX2 pair kernel's own flags, no FMA (the same bits as the portable scalar kernel); empty
# where the build has no AVX2 kernel (dem/CMakeLists.txt).
set(FLOWLAYER_AVX2_KERNEL_FLAGS "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(FLOWLAYER_AVX2_KERNEL_FLAGS -mavx2 -mno-fma -ffp-contract=off)
endif()
# Version, commit and compile flags for provenance (sim/build_info.hpp).
include(cmake/BuildInfo.cmake)
# Install locations (cmake/Install.cmake); the datasets' is compiled into sim/datasets_dir.cpp.
include(GNUInstallDirs)
set(FLOWLAYER_INSTALL_DATASETS_DIR "${CMAKE_INSTALL_DATADIR}/flowlayer/datasets")

add_subdirectory(dem)
add_subdirectory(analysis)
add_subdirectory(sim)
add_subdirectory(tools)
include(cmake/Install.cmake)
if(FLOWLAYER_FUZZ)
  add_subdirectory(fuzz)
endif()

if(FLOWLAYER_BUILD_TESTS)
  find_package(GTest QUIET)
  flowlayer_require(GTest_FOUND "libgtest-dev libgmock-dev" "GoogleTest")
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLOWLAYER_PYTHON)
  add_subdirectory(python)  # after enable_testing: it registers python.pytest
endif()
if(FLOWLAYER_BUILD_BENCH)
  find_package(benchmark QUIET)
  flowlayer_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
  add_subdirectory(bench)
endif()
