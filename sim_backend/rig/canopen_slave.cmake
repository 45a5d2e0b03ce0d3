#The rig's CANopen slave (NMT, SDO server, object dictionary, PDOs, heartbeat, EMCY): sources relative to sim_backend/rig/.
list(APPEND RIG_NODES_SOURCES canopen_slave.cc object_dictionary.cc sdo_server.cc)
