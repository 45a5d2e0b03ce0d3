# wbc: model, dynamics, QP solvers and the whole-body controller. No I/O, threads or clocks
# (docs/architecture.md, "Rule of the house"); files are read only at configure time.
set(WBC_SOURCES
  model.cc
  urdf_loader.cc
  spatial/spatial_inertia.cc
)
# Areas with many files keep their source lists beside them.
set(WBC_DYNAMICS_SOURCES)
set(WBC_QP_SOURCES)
set(WBC_CONTROLLER_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/qp/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/controller/sources.cmake)

add_library(wbc ${WBC_SOURCES} ${WBC_DYNAMICS_SOURCES} ${WBC_QP_SOURCES}
  ${WBC_CONTROLLER_SOURCES})
add_library(wbcd::wbc ALIAS wbc)
wbcd_target_settings(wbc)
target_include_directories(wbc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
if(WBCD_CHECK_RUNTIME_MALLOC)
  target_compile_definitions(wbc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()
target_link_libraries(wbc PUBLIC Eigen3::Eigen PRIVATE wbcd::urdfdom PkgConfig::TINYXML)

# The Ipopt reference QP solver: tests, offline tools, the planner. Never in the tick, and kept
# out of `wbc` so that the daemon does not link Ipopt.
add_library(wbc_ipopt qp/ipopt_solver.cc)
add_library(wbcd::ipopt ALIAS wbc_ipopt)
wbcd_target_settings(wbc_ipopt)
target_link_libraries(wbc_ipopt PUBLIC wbcd::wbc PRIVATE PkgConfig::IPOPT)
