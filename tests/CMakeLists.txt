# SPDX-License-Identifier: GPL-3.0-or-later
# One GoogleTest executable per pipeline stage: tests/<stage>/*_test.cpp -> hpdsmt_<stage>_tests.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(hpdsmt_test_support INTERFACE)
target_include_directories(hpdsmt_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(hpdsmt_test_support INTERFACE
  HPDSMT_DATA_DIR="${HPDSMT_DATA_DIR}"
  HPDSMT_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  HPDSMT_CLI_PATH="$<TARGET_FILE:hpdsmt_cli>"
  HPDSMT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

file(GLOB HPDSMT_TEST_STAGES LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(stage ${HPDSMT_TEST_STAGES})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${stage})
    file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*_test.cpp)
    if(stage_sources)
      set(target hpdsmt_${stage}_tests)
      add_executable(${target} ${stage_sources})
      target_link_libraries(${target} PRIVATE hpdsmt::hpdsmt hpdsmt_test_support GTest::gtest GTest::gtest_main
                            CGAL::CGAL Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json hpdsmt_warnings)
      if(stage STREQUAL "cli")
        add_dependencies(${target} hpdsmt_cli)
      endif()
      gtest_discover_tests(${target} PROPERTIES LABELS ${stage} DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endforeach()
