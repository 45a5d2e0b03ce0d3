# The CAN map (plain data shared by the daemon's loader and wbcd-rig) with the device profiles it
# names (can_profile.h, registered in can_profiles.cc: the loader, the backend and the rig iterate
# over them), and the CAN backend: hal::Backend over SocketCAN, CANopen and the profiles'
# drivers (docs/can.md, docs/can-devices.md).
add_library(hal_can_map
  can_map.cc
  can_profile.cc
  can_profiles.cc
  profiles/base_position.cc
  profiles/cia402_drive.cc
  profiles/hydraulic_joint.cc
  profiles/imu.cc
)
add_library(wbcd::hal_can_map ALIAS hal_can_map)
wbcd_target_settings(hal_can_map)
target_include_directories(hal_can_map PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hal_can_map PUBLIC wbcd::hal wbcd::hal_can wbcd::hal_canopen
  wbcd::hal_devices)

add_library(hal_can_backend
  can_backend.cc
  can_backend_startup.cc
)
add_library(wbcd::hal_can_backend ALIAS hal_can_backend)
wbcd_target_settings(hal_can_backend)
target_include_directories(hal_can_backend PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hal_can_backend PUBLIC wbcd::hal wbcd::hal_can_map wbcd::hal_can
  wbcd::hal_canopen wbcd::hal_devices)
