# common/: what every layer above may use and that knows nothing of the robot (docs/architecture.md,
# "Layers"): the strict YAML reader with file:line errors and the `--set key=value` overrides,
# shared by the daemon's configuration, the CAN map and the scenario files, and the command-line
# parser of every tool (docs/tools.md).
add_library(wbcd_common STATIC yaml_reader.cc yaml_overrides.cc command_line.cc)
add_library(wbcd::common ALIAS wbcd_common)
wbcd_target_settings(wbcd_common)
target_include_directories(wbcd_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_common PUBLIC yaml-cpp Eigen3::Eigen)
# --version (command_line.cc): the version and git commit, read at configure time.
include(WbcdVersion)
target_include_directories(wbcd_common PRIVATE ${WBCD_VERSION_DIR})
