#pragma once
// rig::CanopenSlave: one emulated CANopen node (CiA 301) on a hal::can::Bus, for the vcan test
// rig and the unit tests. It holds the node's object dictionary and runs:
//  * NMT slave: boot-up on power-on and after a reset, then PRE-OPERATIONAL; start / stop /
//    pre-operational / reset node / reset communication. SDO works in PRE-OPERATIONAL and
//    OPERATIONAL, PDOs (and SYNC) only in OPERATIONAL; STOPPED answers NMT only.
//  * SDO server (sdo_server.h) on 0x600 + node.
//  * heartbeat producer, period from 0x1017 [ms]; consumer of the master's heartbeat from 0x1016
//    sub 1 (node id in bits 16-23, time [ms] in bits 0-15). When the master goes silent: EMCY
//    0x8130, OPERATIONAL -> PRE-OPERATIONAL (the default 0x1029 behaviour), and the
//    master-heartbeat-lost callback (a drive faults on it: the daemon died). Monitoring starts
//    at the first heartbeat received (CiA 301), and clears when the master is heard again.
//  * PDOs from 0x1400+ / 0x1600+ (RPDO 1..4) and 0x1800+ / 0x1A00+ (TPDO 1..4), rebuilt at every
//    NMT start, so a mapping the master wrote by SDO is what the node uses. A received RPDO is
//    written into the OD at once (a wrong length is rejected, counted and answered with EMCY
//    0x8210). On SYNC: the sync callback runs (the device reads its RPDO objects and updates its
//    TPDO objects), then the synchronous TPDOs are sent (type 0 and 1: every SYNC; 2..240:
//    every N-th). Event-driven TPDOs (254, 255) go out on TriggerTpdo.
//  * EMCY producer (SendEmcy) on the COB-ID of 0x1014.
// Driven by Process(frame, now_us) for every received frame and Tick(now_us) periodically; many
// slaves can share one bus (CanopenSlaveSet). Not real-time: allocates.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hal/can/bus.h"
#include "hal/can/frame.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/nmt.h"
#include "sim_backend/rig/object_dictionary.h"
#include "sim_backend/rig/sdo_server.h"

namespace rig {

struct CanopenSlaveOptions {
  std::uint32_t device_type = 0;              ///< 0x1000 (e.g. 0x00020192: CiA 402 servo drive)
  std::string device_name = "wbcd rig node";  ///< 0x1008
  std::uint32_t vendor_id = 0;                ///< 0x1018 sub 1
  std::uint32_t product_code = 0;             ///< 0x1018 sub 2
  std::uint16_t heartbeat_ms = 100;           ///< 0x1017 power-on value [ms]
  int mapping_entries = 8;                    ///< entries of each 0x1600+ / 0x1A00+ object
  bool fd = false;                            ///< PDOs up to 64 bytes (CAN FD), else 8
};

struct CanopenSlaveCounters {
  std::int64_t syncs = 0;          ///< SYNCs handled in OPERATIONAL [-]
  std::int64_t rpdos = 0;          ///< RPDOs applied [-]
  std::int64_t rpdo_rejected = 0;  ///< RPDOs of a wrong length [-]
  std::int64_t tpdos = 0;          ///< TPDOs sent [-]
  std::int64_t emcys = 0;          ///< EMCYs sent [-]
  std::int64_t nmt_commands = 0;   ///< NMT commands for this node [-]
  std::int64_t malformed = 0;      ///< frames on this node's ids (or NMT/SYNC) not well formed
  std::int64_t ignored = 0;        ///< frames for other nodes or not for this state [-]
  std::int64_t master_heartbeat_losses = 0;
  std::int64_t pdo_config_errors = 0;  ///< PDOs left disabled at NMT start (bad mapping) [-]
  std::int64_t send_failures = 0;      ///< frames the bus did not take [-]
};

class CanopenSlave {
 public:
  /// Node `node` (1..127) sending on `bus` (not owned; may be shared with other slaves).
  /// Populates the communication objects; add device objects through od() before PowerOn.
  /// Throws std::invalid_argument on a bad node id or a null bus.
  CanopenSlave(hal::can::Bus* bus, hal::canopen::NodeId node, CanopenSlaveOptions options = {});

  ObjectDictionary& od() { return od_; }
  const ObjectDictionary& od() const { return od_; }
  hal::canopen::NodeId node() const { return node_; }

  /// Power-on: the first call saves the OD as its power-on values; sends the boot-up and
  /// enters PRE-OPERATIONAL.
  void PowerOn(std::int64_t now_us);
  /// Power-off: silent until the next PowerOn.
  void PowerOff();

  /// Handles one received frame at `now_us` [us]. Returns whether it concerned this node.
  bool Process(const hal::can::Frame& frame, std::int64_t now_us);
  /// Heartbeat producer and master-heartbeat consumer at `now_us` [us].
  void Tick(std::int64_t now_us);

  /// Sends EMCY `code` with `error_register` (also stored in 0x1001) and manufacturer bytes.
  void SendEmcy(std::uint16_t code, std::uint8_t error_register,
                std::array<std::uint8_t, 5> manufacturer = {});
  /// Sends TPDO `pdo` (1..4) now if it is valid and the node is OPERATIONAL.
  bool TriggerTpdo(int pdo);

  /// Runs on every SYNC in OPERATIONAL, before the TPDOs are sent.
  void set_on_sync(std::function<void(std::int64_t now_us)> f) { on_sync_ = std::move(f); }
  void set_on_master_heartbeat_lost(std::function<void()> f) { on_hb_lost_ = std::move(f); }
  void set_on_state(std::function<void(hal::canopen::NmtState)> f) { on_state_ = std::move(f); }
  /// Runs at reset node (true) / reset communication (false), after the OD was restored.
  void set_on_reset(std::function<void(bool node_reset)> f) { on_reset_ = std::move(f); }

  bool powered() const { return powered_; }
  hal::canopen::NmtState state() const { return state_; }
  bool master_heartbeat_lost() const { return master_lost_; }
  const CanopenSlaveCounters& counters() const { return counters_; }
  const SdoServer& sdo_server() const { return sdo_; }
  /// Whether RPDO / TPDO `pdo` (1..4) is active (built at the last NMT start).
  bool rpdo_active(int pdo) const { return rpdos_[(pdo - 1) & 3].valid; }
  bool tpdo_active(int pdo) const { return tpdos_[(pdo - 1) & 3].valid; }

 private:
  struct Field {
    std::uint16_t index = 0;
    std::uint8_t sub = 0;
    std::uint8_t bytes = 0;
  };
  struct Pdo {
    bool valid = false;
    std::uint32_t cob_id = 0;
    std::uint8_t type = 0;
    std::vector<Field> fields;
    std::size_t bytes = 0;
    int sync_count = 0;
  };

  void AddCommunicationObjects();
  void AddPdoObjects(std::uint16_t comm, std::uint16_t map, std::uint32_t cob_id,
                     std::uint8_t type);
  std::uint32_t CheckMappingCount(std::uint16_t comm, std::uint16_t map, std::uint8_t n) const;
  void Boot(std::int64_t now_us);
  void SetState(hal::canopen::NmtState state);
  void HandleNmt(const hal::can::Frame& frame, std::int64_t now_us);
  void HandleSync(std::int64_t now_us);
  void HandleRpdo(Pdo& pdo, const hal::can::Frame& frame);
  void BuildPdos();
  Pdo BuildPdo(std::uint16_t comm, std::uint16_t map);
  void SendTpdo(const Pdo& pdo);
  void Send(const hal::can::Frame& frame);

  hal::can::Bus* bus_;
  hal::canopen::NodeId node_;
  CanopenSlaveOptions options_;
  ObjectDictionary od_;
  SdoServer sdo_;
  bool powered_ = false;
  bool defaults_saved_ = false;
  hal::canopen::NmtState state_ = hal::canopen::NmtState::kUnknown;
  std::array<Pdo, 4> rpdos_;
  std::array<Pdo, 4> tpdos_;
  std::int64_t last_heartbeat_us_ = 0;
  bool master_active_ = false;  ///< the master's first heartbeat arrived
  bool master_lost_ = false;
  std::int64_t master_last_us_ = 0;
  CanopenSlaveCounters counters_;
  std::function<void(std::int64_t)> on_sync_;
  std::function<void()> on_hb_lost_;
  std::function<void(hal::canopen::NmtState)> on_state_;
  std::function<void(bool)> on_reset_;
};

/// Many slaves behind one bus (one socket of the rig): every received frame goes to every
/// slave.
class CanopenSlaveSet {
 public:
  /// Adds a slave (not owned).
  void Add(CanopenSlave* slave) { slaves_.push_back(slave); }
  /// Receives every pending frame from `bus` and hands it to the slaves; returns the count.
  int ProcessPending(hal::can::Bus& bus, std::int64_t now_us);
  void Tick(std::int64_t now_us);
  /// Frames no slave took [-].
  std::int64_t unclaimed() const { return unclaimed_; }

 private:
  std::vector<CanopenSlave*> slaves_;
  std::int64_t unclaimed_ = 0;
};

}  // namespace rig
