cmake_minimum_required(VERSION 3.22)
project(fluidbed_mr VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the physics is only usable optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(cppzmq REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(tomlplusplus REQUIRED)
find_package(cxxopts REQUIRED)
# Repeatable options (--set, --preset, --merge, compare's maps) are repeated, never split: cxxopts
# splits their values at commas unless told otherwise, so a value or a path with a comma would
# arrive in pieces. The delimiter NUL cannot occur in an argument.
add_compile_definitions("CXXOPTS_VECTOR_DELIMITER=(char)0")
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(GTest REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

include(cmake/fbmr_helpers.cmake)
include(cmake/git_commit.cmake)

enable_testing()

add_subdirectory(common)
add_subdirectory(simulate)
add_subdirectory(mrsim)
add_subdirectory(average)
add_subdirectory(compare)
add_subdirectory(bench)
add_subdirectory(tests)
