# Relative to the including CMakeLists.txt, as CMake reads it.
list(APPEND HIGH_SOURCES high/high.cc)
