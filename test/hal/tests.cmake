# The CAN stack's tests (docs/can.md). Each layer registers its own in a fragment.
include(${CMAKE_CURRENT_LIST_DIR}/can/tests.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/canopen/tests.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/devices/tests.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/can_backend/tests.cmake)
