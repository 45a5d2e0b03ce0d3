#pragma once
// CanMap: the robot on its CAN buses, as config/can/*.yaml describes it (docs/can.md, "The CAN
// map"): the buses, every node (bus, node id, profile, PDO layout), and for the joint nodes the
// model joint and its scaling. Plain data: daemon/config/can_map_loader.h reads and checks it,
// the CAN backend and wbcd-rig both use it, so the two ends of the bus cannot disagree.

#include <cstdint>
#include <string>
#include <vector>

#include "hal/can/bus_load.h"

namespace hal {

struct CanProfile;  // can_profile.h: the profile of a node, registered by name

/// One object in a PDO: CiA 301 mapping entry 0xIIIISSLL.
struct PdoEntryConfig {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bits = 0;  ///< 8, 16 or 32
  bool is_signed = false;
};

/// One PDO: its number (1..4, COB-ID from the pre-defined connection set) and its objects.
struct PdoConfig {
  int number = 1;
  std::vector<PdoEntryConfig> entries;
  int bytes() const {
    int bits = 0;
    for (const PdoEntryConfig& e : entries) bits += e.bits;
    return bits / 8;
  }
};

struct CanBusConfig {
  std::string name;       ///< the map's name for it ("leg_lf")
  std::string interface;  ///< SocketCAN interface ("can0")
  double bitrate_bps = 1e6;
  bool fd = false;                ///< CAN FD frames
  double data_bitrate_bps = 0.0;  ///< CAN FD data phase with BRS; 0: no bit-rate switch
};

/// How a joint node's values map onto the model's joint: q_model = direction * q_node + offset,
/// and the same direction for velocity and torque.
struct JointScalingConfig {
  double counts_per_rad = 1.0;   ///< encoder counts per joint radian, gear included [1/rad]
  double direction = 1.0;        ///< +1 or -1
  double offset_rad = 0.0;       ///< [rad]
  double rated_torque_nm = 1.0;  ///< CiA 402 0x6076: 1000 per-mille [N m] (drives)
  double torque_lsb_nm = 0.01;   ///< torque per LSB [N m] (hydraulic nodes)
};

struct CanDeviceConfig {
  std::string name;                     ///< joint name for joint nodes, or "imu", "base_position"
  const CanProfile* profile = nullptr;  ///< one of CanProfiles(), by the map's name
  int bus = 0;                          ///< index into CanMap::buses
  std::uint8_t node_id = 1;
  std::vector<PdoConfig> rpdos;  ///< master -> node
  std::vector<PdoConfig> tpdos;  ///< node -> master
  int joint = -1;                ///< model joint index (robot.joints order) for joint nodes
  JointScalingConfig scaling;
};

struct CanMap {
  std::string source;  ///< file it was loaded from
  std::vector<CanBusConfig> buses;
  std::vector<CanDeviceConfig> devices;
  double bus_load_ceiling = 0.7;   ///< the start-up refuses a bus above this fraction [0..1]
  int master_heartbeat_ms = 20;    ///< the daemon's heartbeat period (every node consumes it)
  int node_heartbeat_ms = 20;      ///< 0x1017 written to every node
  int heartbeat_timeout_ms = 100;  ///< silence after which a node (or the master) is lost
  int pdo_timeout_periods = 3;     ///< control periods without a node's TPDOs: a timeout
  /// How long Read waits for the TPDOs answering the last SYNC before it uses what it has (CiA
  /// 301's synchronous window, 0x1007) [us]; 0: no wait (their answer has had a whole period).
  /// Only nodes that answered the SYNC before are waited for.
  int tpdo_wait_us = 0;
  int sdo_timeout_ms = 200;     ///< one SDO transfer at start-up
  int enable_timeout_ms = 500;  ///< the 402 / hydraulic enable sequence
};

/// Frames per control period that the map puts on bus `bus` (SYNC, every RPDO and TPDO), with
/// their payload lengths: the input of the bus-load budget (hal/can/bus_load.h).
std::vector<can::FrameShape> CycleFrames(const CanMap& map, int bus);

}  // namespace hal
