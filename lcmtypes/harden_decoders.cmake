# Run as `cmake -DHEADERS="a.hpp;b.hpp" -P harden_decoders.cmake` right after lcm-gen --cpp.
#
# LCM 1.3.1's generated C++ decoders trust two length fields of the wire format:
#   - a string's length prefix (it counts the terminating NUL): 0 or negative makes
#     std::string::assign(p, len - 1) throw std::length_error out of decode();
#   - an array's element count (int32 num_* fields): negative, or far beyond the message, makes
#     std::vector::resize throw or allocate gigabytes before the bounds check reads an element.
# Either turns one packet from anyone on the host into an exception in an LCM callback. This
# script adds the two checks the generator leaves out, so that decode() returns -1 for such a
# message like for any other malformed one (docs/daemon.md, "Threat model"):
#   - a string length must be >= 1 (the NUL) and fit in what is left of the buffer;
#   - an element count must be >= 0 and at most the bytes left (every element takes >= 1 byte).
# Both are necessary conditions of a well-formed message, so nothing valid is refused;
# test/daemon/lcm_decode_test.cc holds the messages that used to throw.
foreach(header IN LISTS HEADERS)
  file(READ "${header}" text)
  set(before "${text}")
  # if(__elem_len > maxlen - pos) return -1;   (and __<field>_len__ for a plain string field)
  string(REGEX REPLACE "if\\((__[A-Za-z0-9_]+) > maxlen - pos\\) return -1;"
                       "if(\\1 <= 0 || \\1 > maxlen - pos) return -1;" text "${text}")
  # this->field.resize(this->num_x);
  string(REGEX REPLACE "([ ]*)(this->[A-Za-z0-9_]+\\.resize\\((this->[A-Za-z0-9_]+)\\);)"
                       "\\1if(\\3 < 0 || \\3 > maxlen - pos) return -1;\n\\1\\2" text "${text}")
  if(NOT text STREQUAL before)
    file(WRITE "${header}" "${text}")
  endif()
endforeach()
