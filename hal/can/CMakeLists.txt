# hal_can: CAN frames, the Bus interface, SocketCAN raw sockets, the in-memory test bus, error
# frames and the bus-load budget. Linux headers only.
add_library(hal_can
  bus.cc
  bus_load.cc
  error_frame.cc
  memory_bus.cc
  socketcan_bus.cc
)
add_library(wbcd::hal_can ALIAS hal_can)
wbcd_target_settings(hal_can)
target_include_directories(hal_can PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
