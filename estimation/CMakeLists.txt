# The estimation layer (docs/architecture.md, "Layers"): the controller's state from the
# sensors, below the daemon and the simulator, which both use it.
add_library(wbcd_estimation STATIC state_from_sensors.cc state_prediction.cc)
add_library(wbcd::estimation ALIAS wbcd_estimation)
wbcd_target_settings(wbcd_estimation)
target_include_directories(wbcd_estimation PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_estimation PUBLIC wbcd::hal Eigen3::Eigen)
