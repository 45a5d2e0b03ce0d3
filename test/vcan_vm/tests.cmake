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
