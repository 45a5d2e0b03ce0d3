# SocketCAN on a real kernel: Debian's kernel under QEMU (test/vcan_vm/README.md). Label
# vcan_vm: `ctest -L vcan_vm` runs these, `ctest -LE vcan_vm` leaves them out. RUN_SERIAL: one
# QEMU at a time (run-in-vm also serialises on a lock). The first run downloads the kernel .deb
# (about 70 MB) into ${CMAKE_BINARY_DIR}/vcan_vm/cache; later runs boot in a few seconds.
add_test(NAME vcan_vm_smoke_test
  COMMAND ${PROJECT_SOURCE_DIR}/test/vcan_vm/run-in-vm
    --build-dir ${CMAKE_BINARY_DIR}/vcan_vm
    --can can0 --can can1:fd
    --cbin ${PROJECT_SOURCE_DIR}/test/vcan_vm/err_inject.c
    --script ${PROJECT_SOURCE_DIR}/test/vcan_vm/smoke.sh
    --out ${CMAKE_BINARY_DIR}/vcan_vm/smoke_out
    --log ${CMAKE_BINARY_DIR}/vcan_vm/smoke_console.log
    --timeout 240
    -- can0 can1)
set_tests_properties(vcan_vm_smoke_test PROPERTIES LABELS vcan_vm TIMEOUT 300 RUN_SERIAL TRUE)

# wbcd drives wbcd-rig over SocketCAN on vcan in the VM: start-up, the cycle on the bus, a short
# drive, and every fault of docs/can.md, "Faults" (can_e2e.sh lists the checks). The buses of
# config/can/towrisir.yaml become vcan interfaces of the same names (FD ones with mtu 72).
add_test(NAME vcan_can_e2e_test
  COMMAND ${PROJECT_SOURCE_DIR}/test/vcan_vm/run-in-vm
    --build-dir ${CMAKE_BINARY_DIR}/vcan_vm
    --can can0:fd --can can1:fd --can can2:fd --can can3:fd --can can4:fd --can can5:fd
    --can can6 --can can7
    --bin $<TARGET_FILE:wbcd> --bin $<TARGET_FILE:wbcd-rig> --bin $<TARGET_FILE:wbcd-planner>
    --bin $<TARGET_FILE:wbcd-cmd> --bin $<TARGET_FILE:hal_socketcan_test>
    --file ${PROJECT_SOURCE_DIR}/config=config
    --script ${PROJECT_SOURCE_DIR}/test/vcan_vm/can_e2e.sh
    --out ${CMAKE_BINARY_DIR}/vcan_vm/can_e2e_out
    --log ${CMAKE_BINARY_DIR}/vcan_vm/can_e2e_console.log
    --timeout 900)
set_tests_properties(vcan_can_e2e_test PROPERTIES LABELS vcan_vm TIMEOUT 960 RUN_SERIAL TRUE)
