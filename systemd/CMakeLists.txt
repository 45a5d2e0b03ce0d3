# systemd units and systemd-networkd files of the robot PC (docs/deploy.md). Nothing to build;
# installed with the project, checked by systemd_units_test (test/daemon/tests.cmake).
#
# The units name the daemon binaries by their installed paths, /usr/lib/wbcd/NAME: install with
# -DCMAKE_INSTALL_PREFIX=/usr (Debian's layout, merged /usr) so that the paths agree.
include(GNUInstallDirs)

set(WBCD_SYSTEMD_UNIT_DIR lib/systemd/system CACHE STRING
    "Where the .service files go, relative to CMAKE_INSTALL_PREFIX")
set(WBCD_SYSTEMD_NETWORK_DIR lib/systemd/network CACHE STRING
    "Where the networkd .network and .link files go, relative to CMAKE_INSTALL_PREFIX")
set(WBCD_SYSUSERS_DIR lib/sysusers.d CACHE STRING
    "Where the sysusers.d file goes, relative to CMAKE_INSTALL_PREFIX")

set(WBCD_SYSTEMD_UNITS
  ${CMAKE_CURRENT_SOURCE_DIR}/wbcd.service
  ${CMAKE_CURRENT_SOURCE_DIR}/wbcd-planner.service
  ${CMAKE_CURRENT_SOURCE_DIR}/wbcd-logger.service
  ${CMAKE_CURRENT_SOURCE_DIR}/wbcd-input-logger.service
  CACHE INTERNAL "The systemd units of wbcd")

install(FILES ${WBCD_SYSTEMD_UNITS} DESTINATION ${WBCD_SYSTEMD_UNIT_DIR})
install(FILES
    80-wbcd-can-fd.network
    80-wbcd-can-classic.network
    80-wbcd-can.link
  DESTINATION ${WBCD_SYSTEMD_NETWORK_DIR})
install(FILES wbcd.sysusers.conf DESTINATION ${WBCD_SYSUSERS_DIR} RENAME wbcd.conf)
