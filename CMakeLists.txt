cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

# Optimization of 3D Models for Fabrication (Zimmer 2014): planar panels, space frames,
# point-folded elements, Zometool. See README.md for the layout.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are linked into the Python extension module too (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FACET_BUILD_TESTS "Build the unit and acceptance tests" ON)
option(FACET_BUILD_BENCH "Build the benchmarks" ON)
option(FACET_BUILD_PYTHON "Build the Python package (pybind11)" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Warnings for our own code only.
add_library(facet_warnings INTERFACE)
target_compile_options(facet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

# CGAL: use GMP/MPFR exact kernels, never the default rounding mode assertions in Release.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

add_subdirectory(src/core)
foreach(module vtpi planar spaceframe pointfold zome zome_approx zome_panel view)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
    set_property(GLOBAL APPEND PROPERTY FACET_MODULES ${module})
  endif()
endforeach()
add_subdirectory(apps)

if(FACET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): the package's pytest suite is registered with ctest (label unit).
if(FACET_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FACET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
