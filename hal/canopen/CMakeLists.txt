# hal_canopen: the CANopen master (CiA 301): NMT, SYNC, SDO client, PDO mapping and process
# image, heartbeat producer and consumer, EMCY. Frames only: no device semantics.
add_library(hal_canopen
  emcy.cc
  heartbeat.cc
  nmt.cc
  pdo.cc
  sdo.cc
  sdo_client.cc
)
add_library(wbcd::hal_canopen ALIAS hal_canopen)
wbcd_target_settings(hal_canopen)
target_include_directories(hal_canopen PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hal_canopen PUBLIC wbcd::hal_can)
