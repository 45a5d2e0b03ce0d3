# The rig's CANopen slave (NMT, SDO server, object dictionary, PDOs, heartbeat, EMCY): sources relative to sim_backend/rig/.
