// libFuzzer target for the LCM decode path: the input is one received message body (or one
// logged event's data). It goes to decode() and to DecodeLcm (lcmtypes/decode.h) of every wbcd
// type, with the generated decoders as the build makes them (lcm-gen, then
// lcmtypes/harden_decoders.cmake): robot_state_t, reference_t, command_t, wbc_status_t,
// hal_status_t. decode() must not throw, and DecodeLcm must agree with it. A message that
// decodes must encode again, and that encoding must decode and encode to the same bytes.
//
// The input is also read as a stream of reference_t, back to back, the way the daemon's LCM
// thread sees a planner's messages: each one that decodes goes to ReferenceValidator::Check
// (daemon/reference_validator.h), so that its range, sequence and rate arithmetic runs on
// hostile values under UBSan; a second validator gets the same bytes through CheckEncoded and
// must give the same verdicts and reasons. An accepted reference must have a CoM height inside
// the limits, within safety.reference_timeout_s of the last accepted one a larger sequence
// number, and a hand force row the controller takes (a known mode; when on, a unit axis within
// 0.1 and a finite force in [0, max_hand_force_n]); a rejection other than a decode failure
// must name its reason.
//
// A crash, a sanitizer report or a broken invariant is a finding. Built and run by
// scripts/fuzz-lcm (clang, -fsanitize=fuzzer,address,undefined). The same file, built with
// -DWBCD_LCM_FUZZ_SEEDS, is the seed writer of that script: `lcm_seed_writer DIR` writes valid
// encodings of every type into DIR.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "daemon/config/reference_limits.h"
#include "daemon/lcm_udp_receiver.h"
#include "daemon/reference_validator.h"
#include "lcmtypes/decode.h"

namespace {

void Check(bool ok) {
  if (!ok) std::abort();
}

template <class T>
std::vector<std::uint8_t> Encode(const T& msg) {
  const int size = msg.getEncodedSize();
  Check(size > 0);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
  const int n = msg.encode(out.data(), 0, size);
  // A string with an embedded NUL is counted whole by getEncodedSize() but encoded up to the
  // NUL (strlen): encode() may use fewer bytes than announced, never more.
  Check(n > 0 && n <= size);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

// Decodes the input as T, with decode() itself and with DecodeLcm: they must agree, and what
// decodes must survive encode -> decode -> encode unchanged. decode() is not wrapped: with the
// checks of harden_decoders.cmake it returns -1 for every malformed message, and an exception
// out of it (a length check missing) ends the run as a crash.
template <class T>
void DecodeAs(const std::uint8_t* data, std::size_t size) {
  T raw;
  const int n = raw.decode(data, 0, static_cast<int>(size));
  Check(n <= static_cast<int>(size));
  T msg;
  const bool decoded = wbcd::DecodeLcm(data, static_cast<std::uint32_t>(size), &msg);
  Check(decoded == (n >= 0));
  if (!decoded) return;
  const std::vector<std::uint8_t> once = Encode(msg);
  Check(once == Encode(raw));
  T again;
  Check(wbcd::DecodeLcm(once.data(), static_cast<std::uint32_t>(once.size()), &again));
  Check(Encode(again) == once);
}

// A reference a 100 Hz planner could send: the validator accepts it.
wbcd::reference_t PlannerReference(std::int64_t utime, std::int64_t seq, double x) {
  wbcd::reference_t r{};
  r.utime = utime;
  r.seq = seq;
  r.validity_us = 50'000;
  r.p_WG[0] = x;
  r.p_WG[2] = 0.5;
  r.v_WG[0] = 1.0;
  r.quat_WB_xyzw[3] = 1.0;
  r.p_WE[0] = x + 0.5;
  r.p_WE[2] = 0.8;
  r.quat_WE_xyzw[3] = 1.0;
  // The hand pushes along y (the wall mission's row): the force checks run on the seeds.
  r.hand_force_mode = wbcd::reference_t::HAND_FORCE_REGULATE;
  r.hand_force_axis_W[1] = 1.0;
  r.hand_force_n = 5.0;
  return r;
}

// The reference of a stream that the input continues, accepted 10 ms before its first one.
const wbcd::reference_t kBase = PlannerReference(990'000, 1, 0.0);

// The input as back-to-back reference_t, 10 ms apart on the receiver's clock (a 100 Hz
// planner, inside safety.reference_timeout_s: the rate check applies), until one does not
// decode; after `base` when it is not null (a stream that is live already: the input's first
// reference is then judged against an accepted one). Returns the number of the input's
// references accepted.
int ValidateReferences(const std::uint8_t* data, std::size_t size, const wbcd::reference_t* base) {
  const wbcd::ReferenceLimits limits;              // the defaults are config/wbcd.yaml's
  constexpr std::int64_t kGapTimeoutUs = 100'000;  // safety.reference_timeout_s = 0.1
  wbcd::ReferenceValidator checked(limits, kGapTimeoutUs), encoded(limits, kGapTimeoutUs);
  std::int64_t now_us = 1'000'000;
  bool have_accepted = false;
  std::int64_t last_seq = 0, last_accepted_us = 0;
  if (base != nullptr) {
    std::vector<std::uint8_t> bytes = Encode(*base);
    wbcd::reference_t out;
    Check(checked.Check(*base, now_us) == wbcd::ReferenceVerdict::kAccepted);
    Check(encoded.CheckEncoded(bytes.data(), static_cast<int>(bytes.size()), now_us, &out) ==
          wbcd::ReferenceVerdict::kAccepted);
    have_accepted = true;
    last_seq = base->seq;
    last_accepted_us = now_us;
    now_us += 10'000;
  }
  const std::int64_t accepted_before = checked.counters().accepted;
  int accepted = 0;
  std::size_t pos = 0;
  while (pos < size) {
    const std::uint8_t* p = data + pos;
    const std::size_t left = size - pos;
    wbcd::reference_t ref, ref_encoded;
    const bool decoded = wbcd::DecodeLcm(p, static_cast<std::uint32_t>(left), &ref);
    const wbcd::ReferenceVerdict b =
        encoded.CheckEncoded(p, static_cast<int>(left), now_us, &ref_encoded);
    if (!decoded) {
      Check(b == wbcd::ReferenceVerdict::kDecode);
      break;
    }
    const wbcd::ReferenceVerdict a = checked.Check(ref, now_us);
    Check(a == b);
    Check(std::strcmp(checked.reason(), encoded.reason()) == 0);
    Check((a == wbcd::ReferenceVerdict::kAccepted) == (*checked.reason() == '\0'));
    if (a == wbcd::ReferenceVerdict::kAccepted) {
      Check(ref.p_WG[2] >= limits.com_z_min_m && ref.p_WG[2] <= limits.com_z_max_m);
      Check(ref.hand_force_mode == wbcd::reference_t::HAND_FORCE_NONE ||
            ref.hand_force_mode == wbcd::reference_t::HAND_FORCE_REGULATE ||
            ref.hand_force_mode == wbcd::reference_t::HAND_FORCE_LIMIT);
      if (ref.hand_force_mode != wbcd::reference_t::HAND_FORCE_NONE) {
        const double* n = ref.hand_force_axis_W;
        Check(std::abs(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) - 1.0) <= 0.1);
        Check(ref.hand_force_n >= 0.0 && ref.hand_force_n <= limits.max_hand_force_n);
      }
      Check(!have_accepted || now_us - last_accepted_us > kGapTimeoutUs || ref.seq > last_seq);
      have_accepted = true;
      last_seq = ref.seq;
      last_accepted_us = now_us;
      ++accepted;
    }
    pos += static_cast<std::size_t>(ref.getEncodedSize());  // fixed size: no strings
    now_us += 10'000;
  }
  Check(checked.counters().accepted == encoded.counters().accepted);
  Check(checked.counters().accepted - accepted_before == accepted);
  return accepted;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;  // an LCM message is one UDP datagram or a fragmented few
  DecodeAs<wbcd::robot_state_t>(data, size);
  DecodeAs<wbcd::reference_t>(data, size);
  DecodeAs<wbcd::command_t>(data, size);
  DecodeAs<wbcd::wbc_status_t>(data, size);
  DecodeAs<wbcd::hal_status_t>(data, size);
  // The input as a UDP datagram for the daemon's own udpm receiver: never past the datagram.
  {
    std::string channel;
    const std::uint8_t* payload = nullptr;
    std::size_t payload_size = 0;
    if (wbcd::LcmUdpReceiver::ParseDatagram(data, size, &channel, &payload, &payload_size) ==
            wbcd::LcmUdpReceiver::Parse::kMessage &&
        (payload < data || payload + payload_size > data + size || channel.size() > 63)) {
      __builtin_trap();
    }
  }
  // A stream that starts with the input, and one that the input continues.
  ValidateReferences(data, size, nullptr);
  ValidateReferences(data, size, &kBase);
  return 0;
}

#ifdef WBCD_LCM_FUZZ_SEEDS
// The seed writer: valid encodings of every type (the samples of the round-trip test), a
// hal_status_t and a wbc_status_t without devices, buses and tasks, and two consecutive
// references a planner could send, which the validator accepts, alone and back to back (also
// after LLVMFuzzerTestOneInput's base reference).
#include <cstdio>
#include <string>

#include "test/daemon/lcmtypes_samples.h"

namespace {

bool Write(const std::string& dir, const char* name, const std::vector<std::uint8_t>& bytes) {
  const std::string path = dir + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lcm_seed_writer DIR\n");
    return 1;
  }
  const std::string dir = argv[1];
  const std::vector<std::uint8_t> ref1 = Encode(PlannerReference(1'000'000, 2, 0.01));
  std::vector<std::uint8_t> pair = ref1;
  const std::vector<std::uint8_t> ref2 = Encode(PlannerReference(1'010'000, 3, 0.02));
  pair.insert(pair.end(), ref2.begin(), ref2.end());
  // Seeds that do not reach the rate check would leave the validator's arithmetic unfuzzed.
  if (ValidateReferences(pair.data(), pair.size(), nullptr) != 2 ||
      ValidateReferences(ref1.data(), ref1.size(), nullptr) != 1 ||
      ValidateReferences(pair.data(), pair.size(), &kBase) != 2) {
    std::fprintf(stderr, "lcm_seed_writer: the planner references are not accepted\n");
    return 1;
  }
  wbcd::hal_status_t hal_empty{};
  wbcd::wbc_status_t status_empty{};
  status_empty.reason_text = "startup";
  const bool ok = Write(dir, "robot_state", Encode(wbcd::test::MakeRobotState())) &&
                  Write(dir, "reference_sample", Encode(wbcd::test::MakeReference())) &&
                  Write(dir, "command", Encode(wbcd::test::MakeCommand())) &&
                  Write(dir, "wbc_status", Encode(wbcd::test::MakeWbcStatus())) &&
                  Write(dir, "wbc_status_no_tasks", Encode(status_empty)) &&
                  Write(dir, "hal_status", Encode(wbcd::test::MakeHalStatus())) &&
                  Write(dir, "hal_status_empty", Encode(hal_empty)) &&
                  Write(dir, "reference", ref1) && Write(dir, "reference_pair", pair);
  if (!ok) {
    std::fprintf(stderr, "lcm_seed_writer: cannot write the seeds into %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
#endif
