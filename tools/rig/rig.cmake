# wbcd-rig (docs/can.md, "The rig"): every CAN node of the map emulated on SocketCAN with the
# Bullet world behind them. A process above the rig's engine, the configuration and CAN map
# loaders and the scenario's standing start (docs/architecture.md, "Layers"). Included from
# tools/CMakeLists.txt.
add_executable(wbcd-rig rig/wbcd_rig_main.cc)
wbcd_target_settings(wbcd-rig)
target_link_libraries(wbcd-rig PRIVATE wbcd::rig_engine wbcd::scenario wbcd::config wbcd::common)
include(GNUInstallDirs)
install(TARGETS wbcd-rig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
