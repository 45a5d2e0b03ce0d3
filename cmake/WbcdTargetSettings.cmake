# Per-target compile settings: C++20, the warning set, -Werror when WBCD_WERROR is on.
# Used by every target of the project instead of global CMAKE_CXX_FLAGS.
function(wbcd_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(WBCD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
