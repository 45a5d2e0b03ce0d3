# LCM message types of wbcd (package `wbcd`). Debian 12 ships LCM 1.3.1 without a CMake package
# or lcmUtilities.cmake, so the code is generated here with lcm-gen at build time, into the build
# tree (docs/daemon.md, "LCM in C++"):
#   wbcd_lcmtypes      INTERFACE library: the generated C++ headers <wbcd/<type>.hpp>
#   wbcd_lcmtypes_jar  wbcd_lcmtypes.jar for lcm-spy (lcm-gen --java, javac, jar against
#                      Debian's /usr/share/java/lcm.jar from liblcm-java), when WBCD_LCM_JAVA is on
include(GNUInstallDirs)

set(WBCD_LCM_TYPES robot_state_t reference_t command_t wbc_status_t hal_status_t)

find_program(LCM_GEN lcm-gen REQUIRED)  # liblcm-bin

set(WBCD_LCM_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(lcm_files)
set(cpp_headers)
set(java_sources)
foreach(type IN LISTS WBCD_LCM_TYPES)
  list(APPEND lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/${type}.lcm)
  list(APPEND cpp_headers ${WBCD_LCM_GEN_DIR}/cpp/wbcd/${type}.hpp)
  list(APPEND java_sources ${WBCD_LCM_GEN_DIR}/java/wbcd/${type}.java)
endforeach()

# --cpp-std c++11: int8 constants become typed `static constexpr` members (1.3.1 still emits
# int32 constants as unnamed enums).
add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${WBCD_LCM_GEN_DIR}/cpp ${lcm_files}
  # The length checks the generated decoders lack (harden_decoders.cmake says which and why).
  COMMAND ${CMAKE_COMMAND} "-DHEADERS=${cpp_headers}" -P
          ${CMAKE_CURRENT_SOURCE_DIR}/harden_decoders.cmake
  DEPENDS ${lcm_files} ${CMAKE_CURRENT_SOURCE_DIR}/harden_decoders.cmake
  COMMENT "lcm-gen --cpp: wbcd LCM types"
  VERBATIM)
add_custom_target(wbcd_lcmtypes_cpp_gen DEPENDS ${cpp_headers})

add_library(wbcd_lcmtypes INTERFACE)
add_library(wbcd::lcmtypes ALIAS wbcd_lcmtypes)
add_dependencies(wbcd_lcmtypes wbcd_lcmtypes_cpp_gen)
# SYSTEM: the generated code is not ours to keep free of -Wextra warnings.
target_include_directories(wbcd_lcmtypes SYSTEM INTERFACE $<BUILD_INTERFACE:${WBCD_LCM_GEN_DIR}/cpp>)
target_link_libraries(wbcd_lcmtypes INTERFACE PkgConfig::LCM)

# The Java jar: optional, on by default. Without a JDK or lcm.jar the C++ side still builds.
option(WBCD_LCM_JAVA "Build wbcd_lcmtypes.jar for lcm-spy (needs a JDK and liblcm-java)" ON)
set(WBCD_LCMTYPES_JAR "" CACHE INTERNAL "The generated types jar for lcm-spy (empty: not built)")
if(WBCD_LCM_JAVA)
  find_package(Java 11 COMPONENTS Development)
  find_file(WBCD_LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)  # liblcm-java
  if(NOT Java_FOUND)
    message(WARNING "wbcd: no Java compiler found (package default-jdk-headless): "
                   "wbcd_lcmtypes.jar is not built, lcm-spy will not decode wbcd types. "
                   "Run scripts/setup, or -DWBCD_LCM_JAVA=OFF to silence this.")
  elseif(NOT WBCD_LCM_JAR)
    message(WARNING "wbcd: /usr/share/java/lcm.jar not found (package liblcm-java): "
                   "wbcd_lcmtypes.jar is not built. Run scripts/setup, or -DWBCD_LCM_JAVA=OFF.")
  else()
    set(jar ${CMAKE_CURRENT_BINARY_DIR}/wbcd_lcmtypes.jar)
    set(classes_dir ${WBCD_LCM_GEN_DIR}/java-classes)
    add_custom_command(
      OUTPUT ${java_sources}
      COMMAND ${LCM_GEN} --java --jpath ${WBCD_LCM_GEN_DIR}/java ${lcm_files}
      DEPENDS ${lcm_files}
      COMMENT "lcm-gen --java: wbcd LCM types"
      VERBATIM)
    # A fresh class folder each time: a type removed from the list leaves no stale class behind.
    add_custom_command(
      OUTPUT ${jar}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${classes_dir}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${classes_dir}
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${WBCD_LCM_JAR}
              -d ${classes_dir} ${java_sources}
      COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${classes_dir} .
      DEPENDS ${java_sources}
      COMMENT "javac + jar: wbcd_lcmtypes.jar"
      VERBATIM)
    add_custom_target(wbcd_lcmtypes_jar ALL DEPENDS ${jar})
    set(WBCD_LCMTYPES_JAR ${jar} CACHE INTERNAL "The generated types jar for lcm-spy")
    install(FILES ${jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/wbcd)
  endif()
endif()
