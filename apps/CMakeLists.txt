# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB HPDSMT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hpdsmt/*.cpp)
add_executable(hpdsmt_cli ${HPDSMT_APP_SOURCES})
set_target_properties(hpdsmt_cli PROPERTIES OUTPUT_NAME hpdsmt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(hpdsmt_cli PRIVATE hpdsmt::hpdsmt CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb hpdsmt_warnings)
