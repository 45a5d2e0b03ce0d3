add_library(low low/sideways.cc)
add_library(fake::low ALIAS low)
add_library(high high/high.cc)
# A comment naming target_link_libraries(low PUBLIC high) is not a command.
target_link_libraries(high PRIVATE fake::low
  Threads::Threads)
