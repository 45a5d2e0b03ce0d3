# wbc: model, dynamics, QP solvers and the whole-body controller. No I/O, threads or clocks
# (docs/architecture.md, "Rule of the house"); files are read only at configure time.
#
# One target per folder, each a layer of docs/architecture.md ("Layers"), so that a link that
# goes up or sideways (the QP using the controller) fails scripts/check-layers, not only an
# include. Bottom up: wbc_spatial, wbc_model (the URDF loader, with urdfdom and TinyXML),
# wbc_dynamics, wbc_qp (beside the others: it knows no robot), wbc_controller. wbc/errors.h and
# common/robot_layout.h are header-only: the project include directory reaches them, so that
# wbc links no YAML library.

# Every wbc target: the project's settings, the include root and Eigen with the same
# EIGEN_RUNTIME_NO_MALLOC as every user (top-level CMakeLists.txt: one definition, no ODR mix).
# The targets and their aliases are spelt out below, where scripts/check-layers reads them.
function(wbc_target_settings target)
  wbcd_target_settings(${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  if(WBCD_CHECK_RUNTIME_MALLOC)
    target_compile_definitions(${target} PUBLIC EIGEN_RUNTIME_NO_MALLOC)
  endif()
endfunction()

# The libraries of the tick are built with -O3 in Release builds (the release and ci presets):
# measured on the tick and the dynamics benchmarks, docs/benchmarks.md ("The controller tick"). Still
# no -march: the robot PC is not the build machine.
function(wbc_tick_optimization target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O3>)
endfunction()

# Areas with many files keep their source lists beside them.
set(WBC_DYNAMICS_SOURCES)
set(WBC_QP_SOURCES)
set(WBC_CONTROLLER_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/qp/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/controller/sources.cmake)

add_library(wbc_spatial spatial/spatial_inertia.cc)
add_library(wbcd::wbc_spatial ALIAS wbc_spatial)
wbc_target_settings(wbc_spatial)
wbc_tick_optimization(wbc_spatial)

# The model is a target of its own, not part of wbc_dynamics: it is what reads the URDF at
# start-up (urdfdom, TinyXML), and its users that need no dynamics (the model loader's tests) stay
# without the tick's algorithms, and the dynamics without the XML parsers.
add_library(wbc_model model.cc urdf_loader.cc)
add_library(wbcd::wbc_model ALIAS wbc_model)
wbc_target_settings(wbc_model)
target_link_libraries(wbc_model PUBLIC wbcd::wbc_spatial PRIVATE wbcd::urdfdom PkgConfig::TINYXML)

add_library(wbc_dynamics ${WBC_DYNAMICS_SOURCES})
add_library(wbcd::wbc_dynamics ALIAS wbc_dynamics)
wbc_target_settings(wbc_dynamics)
wbc_tick_optimization(wbc_dynamics)
target_link_libraries(wbc_dynamics PUBLIC wbcd::wbc_model wbcd::wbc_spatial)

add_library(wbc_qp ${WBC_QP_SOURCES})
add_library(wbcd::wbc_qp ALIAS wbc_qp)
wbc_target_settings(wbc_qp)
wbc_tick_optimization(wbc_qp)

add_library(wbc_controller ${WBC_CONTROLLER_SOURCES})
add_library(wbcd::wbc_controller ALIAS wbc_controller)
wbc_target_settings(wbc_controller)
wbc_tick_optimization(wbc_controller)
target_link_libraries(wbc_controller PUBLIC wbcd::wbc_dynamics wbcd::wbc_model wbcd::wbc_spatial
  wbcd::wbc_qp)

# The Ipopt reference QP solver: tests, offline tools, the planner. Never in the tick, and kept
# out of wbc_qp so that the daemon does not link Ipopt.
add_library(wbc_ipopt qp/ipopt_solver.cc)
add_library(wbcd::ipopt ALIAS wbc_ipopt)
wbc_target_settings(wbc_ipopt)
target_link_libraries(wbc_ipopt PUBLIC wbcd::wbc_qp PRIVATE PkgConfig::IPOPT)
