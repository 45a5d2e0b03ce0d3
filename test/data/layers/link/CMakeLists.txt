add_library(low low/sideways.cc)
add_library(fake::low ALIAS low)
add_library(high high/high.cc)
set(HIGH_LIBS fake::low)
target_link_libraries(high PUBLIC ${HIGH_LIBS})
target_link_libraries(low
  PRIVATE high)
