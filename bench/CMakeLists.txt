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
target_link_libraries(hpdsmt_peers PRIVATE hpdsmt::hpdsmt CGAL::CGAL CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(hpdsmt_peers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
# The project's warnings but -Wnull-dereference: CGAL's Surface_mesh and remeshing inline into
# false positives of it in their own headers (hpdsmt_warnings would put it back last).
target_compile_options(hpdsmt_peers PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast -Wunused)

# Fast smoke tests of the peers tool (label bench; well under a second each): each method reaches
# its count on the repository's trefoil (3,840 triangles), bad input exits non-zero.
if(HPDSMT_BUILD_TESTS)
  set(_trefoil ${PROJECT_SOURCE_DIR}/data/trefoil.off)
  foreach(method ems lt remesh)
    add_test(NAME peers_${method}_trefoil
             COMMAND hpdsmt_peers ${method} ${_trefoil} -o ${PROJECT_BINARY_DIR}/bench/peers_${method}_test.off -n 200)
    set_tests_properties(peers_${method}_trefoil PROPERTIES LABELS bench)
  endforeach()
  # EMS and LT land exactly on an even count; the remeshing within its 2 % tolerance.
  set_tests_properties(peers_ems_trefoil peers_lt_trefoil PROPERTIES PASS_REGULAR_EXPRESSION "\"triangles\": 200,")
  set_tests_properties(peers_remesh_trefoil PROPERTIES PASS_REGULAR_EXPRESSION "\"within_tolerance\": true")
  add_test(NAME peers_missing_input COMMAND hpdsmt_peers ems ${PROJECT_SOURCE_DIR}/data/no-such-mesh.off
                                            -o ${PROJECT_BINARY_DIR}/bench/peers_missing.off -n 200)
  add_test(NAME peers_too_many_triangles COMMAND hpdsmt_peers lt ${_trefoil}
                                                 -o ${PROJECT_BINARY_DIR}/bench/peers_big.off -n 100000)
  set_tests_properties(peers_missing_input peers_too_many_triangles PROPERTIES WILL_FAIL TRUE LABELS bench)
endif()
