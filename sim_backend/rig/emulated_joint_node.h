#pragma once
// rig::EmulatedJointNode: what the rig's two joint node emulations (Cia402Device,
// HydraulicJointDevice) share: the fault reset edge of their command word, the encoder (position
// and velocity actual, which a stuck sensor stops updating), the last error code, the EMCY queue
// and the fault hooks of the rig's command line (docs/can-devices.md, "Fault hooks of the rig").
// Each device keeps its own state machine and its own InjectFault (a CiA 402 drive passes
// through FAULT REACTION ACTIVE, a hydraulic node faults at once).

#include <cstdint>

#include "hal/devices/emergency.h"

namespace rig {

/// Whether an injected fault can be reset by the master (kTransient), or stays until the rig
/// clears it (kLatched: a fault reset is then refused and the node stays in FAULT).
enum class FaultPersistence : std::uint8_t { kTransient, kLatched };

class EmulatedJointNode {
 public:
  /// Position actual [counts]; ignored while the position sensor is stuck.
  void SetPositionActual(std::int32_t counts) noexcept {
    if (!sensor_stuck_) position_counts_ = counts;
  }
  /// Velocity actual [counts/s]; ignored while the position sensor is stuck.
  void SetVelocityActual(std::int32_t counts_per_s) noexcept {
    if (!sensor_stuck_) velocity_counts_s_ = counts_per_s;
  }
  std::int32_t position_actual() const noexcept { return position_counts_; }
  std::int32_t velocity_actual() const noexcept { return velocity_counts_s_; }
  /// The last fault's code (0x603F, 0x2102), 0 after a successful fault reset.
  std::uint16_t error_code() const noexcept { return error_code_; }
  /// Pops the oldest pending EMCY (a fault's code; 0x0000 after a fault reset).
  bool TakeEmcy(hal::devices::Emcy* out) noexcept { return emcy_.Take(out); }

  /// Freezes (true) or releases the encoder: position and velocity stop updating.
  void StickPositionSensor(bool stuck) noexcept { sensor_stuck_ = stuck; }
  bool position_sensor_stuck() const noexcept { return sensor_stuck_; }
  /// Clears what the rig injected: a latched fault condition and a stuck sensor. It does not
  /// leave FAULT: the master's fault reset does.
  void ClearInjectedFaults() noexcept {
    fault_latched_ = false;
    sensor_stuck_ = false;
  }

 protected:
  /// `reset_bit`: the command word's fault reset bit (402: bit 7; hydraulic: bit 3).
  explicit EmulatedJointNode(std::uint16_t reset_bit) noexcept : reset_bit_(reset_bit) {}

  /// Takes the command word; a 0 -> 1 change of the reset bit is a fault reset edge.
  void TakeCommandWord(std::uint16_t word) noexcept {
    if (!(command_word_ & reset_bit_) && (word & reset_bit_)) reset_edge_ = true;
    command_word_ = word;
  }
  /// Records a fault: its code, an EMCY, and whether it refuses resets.
  void RecordFault(std::uint16_t error_code, FaultPersistence persistence) noexcept {
    if (persistence == FaultPersistence::kLatched) fault_latched_ = true;
    error_code_ = error_code;
    emcy_.Push(error_code);
  }
  /// In FAULT: whether a reset edge came and is accepted. A latched cause refuses it and says
  /// so again (its EMCY); an accepted reset clears the code and sends the "error reset" EMCY.
  bool TakeResetEdge() noexcept {
    if (!reset_edge_) return false;
    if (fault_latched_) {
      emcy_.Push(error_code_);
      return false;
    }
    error_code_ = hal::devices::kErrorNone;
    emcy_.Push(hal::devices::kErrorNone);
    return true;
  }
  /// The end of a Step: an edge acts in the cycle it came in, or not at all.
  void EndStep() noexcept { reset_edge_ = false; }

  std::uint16_t command_word() const noexcept { return command_word_; }

 private:
  std::uint16_t reset_bit_;
  std::uint16_t command_word_ = 0;
  bool reset_edge_ = false;  // the reset bit rose since the last Step
  std::uint16_t error_code_ = hal::devices::kErrorNone;
  bool fault_latched_ = false;
  bool sensor_stuck_ = false;
  std::int32_t position_counts_ = 0;
  std::int32_t velocity_counts_s_ = 0;
  hal::devices::EmcyQueue emcy_;
};

}  // namespace rig
