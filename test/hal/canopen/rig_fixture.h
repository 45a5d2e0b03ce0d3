#pragma once
// A master endpoint and one rig CANopen slave on an in-memory CAN network. The memory bus is
// single-threaded, so the blocking SDO helpers pump the slave through SdoOptions::idle.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/can/memory_bus.h"
#include "hal/canopen/sdo_client.h"
#include "sim_backend/rig/canopen_slave.h"

namespace wbcd::test {

inline constexpr hal::canopen::NodeId kSlaveNode = 5;
inline constexpr hal::canopen::NodeId kMasterNode = 0x7F;

class RigFixture : public ::testing::Test {
 protected:
  RigFixture()
      : master_(network_.AddEndpoint()),
        rig_bus_(network_.AddEndpoint()),
        slave_(rig_bus_, kSlaveNode) {
    slaves_.Add(&slave_);
    options_.timeout_ms = 50;
    options_.poll_interval_us = 50;
    options_.idle = [this] { Pump(); };
    options_.on_other_frame = [this](const hal::can::Frame& f) { others_.push_back(f); };
  }

  /// Lets the slave handle what the master sent.
  void Pump() { slaves_.ProcessPending(*rig_bus_, network_.now_us()); }

  /// Everything the master received since the last call.
  std::vector<hal::can::Frame> Drain() {
    std::vector<hal::can::Frame> out;
    hal::can::Frame f;
    while (master_->Receive(&f) == hal::can::ReceiveStatus::kFrame) out.push_back(f);
    return out;
  }

  /// Sends from the master and lets the slave handle it.
  void MasterSend(const hal::can::Frame& f) {
    ASSERT_EQ(master_->Send(f), hal::can::SendStatus::kOk);
    Pump();
  }

  hal::can::MemoryBusNetwork network_;
  hal::can::MemoryEndpoint* master_;
  hal::can::MemoryEndpoint* rig_bus_;
  rig::CanopenSlave slave_;
  rig::CanopenSlaveSet slaves_;
  hal::canopen::SdoOptions options_;
  std::vector<hal::can::Frame> others_;  ///< frames the SDO helpers passed on
};

}  // namespace wbcd::test
