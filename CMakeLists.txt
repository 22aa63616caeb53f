# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(hpdsmt VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Good random multi-triangulation of surfaces (HPDS-MT)")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(HPDSMT_TOP_LEVEL ON)
else()
  set(HPDSMT_TOP_LEVEL OFF)
endif()

option(HPDSMT_BUILD_TESTS "Build the tests" ${HPDSMT_TOP_LEVEL})
option(HPDSMT_BUILD_BENCH "Build the benchmarks" ${HPDSMT_TOP_LEVEL})
option(HPDSMT_BUILD_APPS "Build the hpdsmt command-line tool" ON)
option(HPDSMT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
set(HPDSMT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared test meshes (tests that need it skip when absent)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# CGAL's TBB support (its parallel 3D Delaunay insertion), for every target, so that all
# translation units see the same CGAL.
add_compile_definitions(CGAL_LINKED_WITH_TBB)

add_library(hpdsmt_warnings INTERFACE)
target_compile_options(hpdsmt_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                       -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)

add_library(hpdsmt_sanitize INTERFACE)
if(HPDSMT_SANITIZE)
  target_compile_options(hpdsmt_sanitize INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(hpdsmt_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# The library: one folder per pipeline stage under src/, public headers under include/hpdsmt/.
file(GLOB_RECURSE HPDSMT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(hpdsmt ${HPDSMT_SOURCES})
add_library(hpdsmt::hpdsmt ALIAS hpdsmt)
target_include_directories(hpdsmt PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hpdsmt
  PUBLIC Threads::Threads
  PRIVATE CGAL::CGAL Eigen3::Eigen TBB::tbb TBB::tbbmalloc nlohmann_json::nlohmann_json
          hpdsmt_warnings hpdsmt_sanitize)
target_link_libraries(hpdsmt INTERFACE hpdsmt_sanitize)
target_compile_definitions(hpdsmt PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
# Hole filling fairs with CGAL's Eigen sparse solver traits, which CGAL enables with this macro
# (what its CGAL::Eigen3_support target sets); only that file uses them.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/mesh/hole_filling.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)

configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/hpdsmt/version.h @ONLY)

if(HPDSMT_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(HPDSMT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(HPDSMT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
