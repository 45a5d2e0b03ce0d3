#pragma once
// What a backend reports about its devices and buses besides the measurements: the per-tick
// fault (mapped by the daemon onto its safety reasons) and the health table it publishes as
// hal_status_t. Fixed-size plain data: the tick copies it into its snapshot without allocating.

#include <array>
#include <cstdint>

namespace hal {

/// Devices and buses a HealthReport holds (TowrISIR's CAN map has 24 nodes on 7 buses).
inline constexpr int kMaxHealthDevices = 32;
inline constexpr int kMaxHealthBuses = 8;

/// hal_status_t.DEVICE_*.
enum class DeviceHealth : std::int8_t {
  kUnknown = 0,         ///< never heard from
  kOffline = 1,         ///< heartbeat or PDOs missing
  kPreoperational = 2,  ///< NMT pre-operational, configuring
  kDisabled = 3,        ///< operational, power stage off / hold
  kEnabled = 4,         ///< torque follows the command
  kFault = 5,           ///< the device reports a fault (402 FAULT, EMCY)
};

struct DeviceReport {
  DeviceHealth state = DeviceHealth::kUnknown;
  std::int32_t error_code = 0;  ///< last EMCY / 0x603F error code, 0 for none
  std::int64_t age_us = 0;      ///< since the device was last heard from [us]
  std::int64_t timeouts = 0;    ///< heartbeat or PDO timeouts since start [-]
  std::int64_t emcy_count = 0;  ///< EMCY messages since start [-]
  std::int64_t rx_frames = 0;   ///< frames received from it since start [-]
  /// Frames from it that did not decode since start (a PDO of the wrong length, a short EMCY
  /// or heartbeat); dropped, so a persisting one becomes a PDO timeout [-].
  std::int64_t bad_frames = 0;
  std::uint32_t last_bad_frame_id = 0;  ///< CAN id of the latest of them [-]
  std::uint8_t last_bad_frame_len = 0;  ///< its data length [bytes]
  std::int64_t resets = 0;  ///< boot-ups after operational since start (kDeviceReset) [-]
};

struct BusReport {
  std::int8_t state = 0;  ///< hal_status_t.BUS_* (hal::can::BusState)
  std::int64_t rx_frames = 0;
  std::int64_t tx_frames = 0;
  std::int64_t error_frames = 0;
  std::int64_t tx_dropped = 0;  ///< frames the kernel refused to queue (ENOBUFS)
  std::int64_t rx_dropped = 0;  ///< frames the kernel dropped for lack of room (SO_RXQ_OVFL)
  /// Reads that were not a whole frame, and frames the id filters let through that no node of
  /// the map sends (extended, RTR, an id of no node): 0 unless something is wrong [-].
  std::int64_t bad_frames = 0;
  double load = 0.0;  ///< budgeted load at the control rate [0..1]
};

struct HealthReport {
  std::int32_t num_devices = 0;
  std::array<DeviceReport, kMaxHealthDevices> devices{};
  std::int32_t num_buses = 0;
  std::array<BusReport, kMaxHealthBuses> buses{};
};

/// The first fault the backend sees this tick, by kind (the daemon maps it to a reason).
enum class FaultKind : std::uint8_t {
  kNone = 0,
  kDeviceFault,      ///< a device in FAULT (CiA 402 FAULT, EMCY with an error)
  kDeviceTimeout,    ///< a device's heartbeat or PDOs missing beyond their timeout
  kBusOff,           ///< a bus went bus-off (or its interface went down)
  kBusErrorPassive,  ///< a bus went error-passive
  kSensorStale,      ///< a sensor node repeats an old sample (its sequence counter is stuck)
  /// A node reset (boot-up after operational): its PDO mapping and mode are its defaults, so
  /// it stays pre-operational until the daemon configures it again (a restart).
  kDeviceReset,
};

struct FaultReport {
  FaultKind kind = FaultKind::kNone;
  std::int16_t device = -1;  ///< index into device_names(), -1 for none
  std::int16_t bus = -1;     ///< index into bus_names(), -1 for none
  std::uint32_t code = 0;    ///< the device's error code (EMCY), 0 for none
};

}  // namespace hal
