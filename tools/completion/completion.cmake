# Bash completion (docs/tools.md, "Bash completion"): one script, installed under every tool's
# name so that bash-completion finds it when a tool's name is first completed. Included from
# tools/CMakeLists.txt, so CMAKE_CURRENT_SOURCE_DIR is tools/.
include(GNUInstallDirs)
foreach(tool wbcd wbcd-planner wbcd-cmd wbcd-rig wbcd-sim wbcd-log wbcd-model wbcd-qp wbcd-status)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/completion/wbcd.bash
    DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ${tool})
endforeach()
