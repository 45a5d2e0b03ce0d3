# CANopen master tests (hal/canopen, and the rig's CANopen slave in sim_backend/rig).
