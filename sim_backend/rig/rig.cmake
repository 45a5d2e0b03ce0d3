#The rig's engine (docs/can.md, "The rig"): the nodes with their devices, the Bullet world behind them, the
#fault script.Sources relative to sim_backend / rig /.
set(RIG_ENGINE_SOURCES fault_script.cc rig_node.cc rig.cc)
