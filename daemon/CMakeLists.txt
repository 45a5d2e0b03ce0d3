# daemon: the configuration loader now; the RT loop, state machine and LCM bridge later.
add_library(wbcd_config
  config/yaml_reader.cc
  config/config_loader.cc
  config/yaml_overrides.cc
)
add_library(wbcd::config ALIAS wbcd_config)
wbcd_target_settings(wbcd_config)
target_include_directories(wbcd_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_config PUBLIC wbcd::wbc PRIVATE yaml-cpp)

# Lock-free primitives between the RT thread and the others (header-only, issue 7).
add_library(wbcd_rt INTERFACE)
add_library(wbcd::rt ALIAS wbcd_rt)
target_include_directories(wbcd_rt INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(wbcd_rt INTERFACE cxx_std_20)

# TODO(issue 7): the daemon and planner binaries, once they exist, go where the units expect
# them (systemd/wbcd.service, wbcd-planner.service: /usr/lib/wbcd/NAME):
#   install(TARGETS wbcd wbcd-planner RUNTIME DESTINATION lib/wbcd)
