#The whole - body controller(issue 5) : contact elimination, Algorithm 1, eq.(20).
list(APPEND WBC_CONTROLLER_SOURCES controller / contact_elimination.cc controller /
     truncated_inverse.cc controller / nullspace_task_maps.cc)
