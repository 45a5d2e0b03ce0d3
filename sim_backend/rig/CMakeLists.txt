# The vcan loopback test rig (docs/can.md, "The rig"): CAN node emulations (rig_nodes) and the
# wbcd-rig executable that puts the Bullet world behind them. Each part lists its sources in a
# fragment.
set(RIG_NODES_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/canopen_slave.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/devices.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/rig.cmake)
if(RIG_NODES_SOURCES)
  add_library(rig_nodes ${RIG_NODES_SOURCES})
  add_library(wbcd::rig_nodes ALIAS rig_nodes)
  wbcd_target_settings(rig_nodes)
  target_include_directories(rig_nodes PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(rig_nodes PUBLIC wbcd::hal_can)
  if(TARGET hal_canopen)
    target_link_libraries(rig_nodes PUBLIC wbcd::hal_canopen)
  endif()
  if(TARGET hal_devices)
    target_link_libraries(rig_nodes PUBLIC wbcd::hal_devices)
  endif()
endif()

add_library(rig_engine ${RIG_ENGINE_SOURCES})
add_library(wbcd::rig_engine ALIAS rig_engine)
wbcd_target_settings(rig_engine)
target_include_directories(rig_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rig_engine PUBLIC wbcd::rig_nodes wbcd::hal_can_map wbcd::sim_backend)

