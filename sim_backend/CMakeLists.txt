# sim_backend: the Bullet world built from the same URDF (double precision Bullet).
set(SIM_BACKEND_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(sim_backend ${SIM_BACKEND_SOURCES})
add_library(wbcd::sim_backend ALIAS sim_backend)
wbcd_target_settings(sim_backend)
target_include_directories(sim_backend PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(sim_backend PUBLIC wbcd::wbc_dynamics wbcd::hal PkgConfig::BULLET)
add_subdirectory(rig)
