# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks (Google Benchmark): bench/*_bench.cpp -> one executable each. Never run by the tests.
find_package(benchmark REQUIRED)
file(GLOB HPDSMT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${HPDSMT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hpdsmt::hpdsmt benchmark::benchmark CGAL::CGAL hpdsmt_warnings)
  target_compile_definitions(${name} PRIVATE HPDSMT_DATA_DIR="${HPDSMT_DATA_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()

# The peers of the evaluation (bench/evaluate.sh, issue 6): CGAL EMS, Lindstrom-Turk and
# isotropic remeshing to a triangle count, as a command-line tool (not a Google Benchmark).
add_executable(hpdsmt_peers ${CMAKE_CURRENT_SOURCE_DIR}/peers.cpp)
target_link_libraries(hpdsmt_peers PRIVATE hpdsmt::hpdsmt CGAL::CGAL CLI11::CLI11 nlohmann_json::nlohmann_json hpdsmt_warnings)
set_target_properties(hpdsmt_peers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
# CGAL's remeshing inlines into a -Wnull-dereference false positive in Surface_mesh.h.
target_compile_options(hpdsmt_peers PRIVATE -Wno-null-dereference)
