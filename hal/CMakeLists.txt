# hal: the backend interface and its I/O types (hal::Backend). Knows nothing of the controller.
add_library(hal backend.cc)
add_library(wbcd::hal ALIAS hal)
wbcd_target_settings(hal)
target_include_directories(hal PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hal PUBLIC Eigen3::Eigen)
# The same Eigen definition as wbc (top-level CMakeLists.txt): no ODR mix with the daemon's units.
if(WBCD_CHECK_RUNTIME_MALLOC)
  target_compile_definitions(hal PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()

# The CAN stack (docs/can.md), bottom up: the transport (hal/can), CANopen (hal/canopen), the
# device profiles (hal/devices), and the CAN backend that joins them to hal::Backend.
add_subdirectory(can)
add_subdirectory(canopen)
add_subdirectory(devices)
add_subdirectory(can_backend)
