// Writes the encoding of one sample of every wbcd LCM type to DIR/<type>.bin, for
// LcmInterop.java (lcmtypes_interop_test): the Java classes that lcm-spy uses must decode what
// the C++ daemon publishes, byte for byte.

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "test/daemon/lcmtypes_samples.h"

namespace {

template <typename Msg>
bool Write(const std::string& dir, const Msg& m) {
  std::vector<char> buf(static_cast<std::size_t>(m.getEncodedSize()));
  if (m.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) {
    return false;
  }
  std::ofstream out(dir + "/" + Msg::getTypeName() + ".bin", std::ios::binary);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  namespace t = wbcd::test;
  const bool ok = Write(dir, t::MakeRobotState()) && Write(dir, t::MakeReference()) &&
                  Write(dir, t::MakeCommand()) && Write(dir, t::MakeWbcStatus()) &&
                  Write(dir, t::MakeHalStatus());
  if (!ok) {
    std::fprintf(stderr, "cannot write the samples to %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
