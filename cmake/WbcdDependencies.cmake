# Every dependency is a Debian 12 package, found the way that package supports.
# scripts/setup installs them by name.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)      # libeigen3-dev
find_package(urdfdom REQUIRED)                    # liburdfdom-dev
find_package(yaml-cpp REQUIRED)                   # libyaml-cpp-dev
find_package(nlohmann_json 3 REQUIRED)            # nlohmann-json3-dev (tool output, state files)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)                  # coinor-libipopt-dev
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)        # libbullet-dev
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)                      # liblcm-dev (+ libglib2.0-dev)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)           # libsystemd-dev
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)              # libtinyxml-dev (urdfdom parses with it)
if(WBCD_BUILD_TESTS)
  find_package(GTest REQUIRED)                    # libgtest-dev
endif()
if(WBCD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                # libbenchmark-dev
endif()

# urdfdom 3.0 exports plain variables, not an imported target: wrap them once.
if(NOT TARGET wbcd::urdfdom)
  add_library(wbcd_urdfdom INTERFACE)
  add_library(wbcd::urdfdom ALIAS wbcd_urdfdom)
  target_include_directories(wbcd_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(wbcd_urdfdom INTERFACE ${urdfdom_LIBRARIES})
endif()
