// The CAN backend against the rig over in-memory buses: start-up (NMT, SDO configuration, PDO
// mapping, CiA 402 enable), the state that comes back, and the faults (docs/can.md, "Faults") as
// the backend
// reports them (the daemon maps them onto its safety reasons: rt_loop.cc).
#include <gtest/gtest.h>

#include "hal/can_backend/can_profile.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/nmt.h"
#include "sim_backend/rig/node_device.h"
#include "test/hal/can_backend/rig_fixture.h"
#include "test/support/no_alloc_guard.h"

namespace wbcd::test {
namespace {

class CanBackendRigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    f_ = std::make_unique<CanRigFixture>();
    f_->backend_->Configure();
    f_->backend_->Activate();
  }
  // Runs `n` cycles with torque on (zero torque: the robot is held by nothing but its own
  // drives, which is enough for a few ms) and returns the last read status.
  hal::IoStatus Run(int n, bool torque_on = true) {
    hal::IoStatus s = hal::IoStatus::kOk;
    for (int i = 0; i < n; ++i) s = f_->Cycle(torque_on);
    return s;
  }
  // A fault command of the rig, now.
  void Inject(rig::FaultAction action, const std::string& target, std::uint16_t code = 0) {
    f_->rig_->Apply({0.0, action, target, code, 0.0, "test"}, f_->NowUs());
  }
  // Cycles until a read fails, at most 10; returns how many it took (11: none failed).
  int CyclesUntilReadFails() {
    for (int cycles = 1; cycles <= 10; ++cycles) {
      if (Run(1) != hal::IoStatus::kOk) return cycles;
    }
    return 11;
  }
  // The node's first TPDO, shorter than its mapping (the longest valid frame length that is).
  hal::can::Frame MalformedTpdo1(const hal::CanDeviceConfig& dev) const {
    hal::can::Frame f;
    f.id = hal::canopen::TpdoCobId(dev.tpdos.front().number, dev.node_id);
    f.fd = f_->map_.buses[static_cast<std::size_t>(dev.bus)].fd;
    f.len = static_cast<std::uint8_t>(dev.tpdos.front().bytes() - 1);
    while (!hal::can::IsValidLength(f.len, f.fd)) --f.len;
    return f;
  }
  std::unique_ptr<CanRigFixture> f_;
};

// Every profile of the registry has its node side in the rig, and the other way round: a map
// the daemon accepts is one the rig emulates (docs/can-devices.md, "Adding a device").
TEST(CanProfileTest, EveryProfileHasItsNodeSideInTheRig) {
  for (const hal::CanProfile* p : hal::CanProfiles()) {
    EXPECT_NE(rig::FindRigProfile(p->name), nullptr) << p->name;
  }
  for (const rig::RigProfile* r : rig::RigProfiles()) {
    EXPECT_NE(hal::FindCanProfile(r->name), nullptr) << r->name;
  }
  EXPECT_EQ(hal::FindCanProfile("lidar"), nullptr);
}

// A driver finds its objects in the node's process image by name (index, sub): a layout that
// lacks one is refused at start-up, naming the node, the profile and the object.
TEST(CanProfileTest, ADriverRefusesALayoutWithoutItsObjects) {
  const hal::CanProfile* imu = hal::FindCanProfile("imu");
  ASSERT_NE(imu, nullptr);
  hal::CanDeviceConfig config;
  config.name = "imu";
  config.profile = imu;
  hal::canopen::ProcessImage image;
  for (const hal::devices::ObjectRef& o : imu->tpdo_objects) {
    if (o.index != 0x2202) image.Add(o.index, o.sub);  // all but the status
  }
  try {
    imu->make({config, image, 1e9, "the map: node 100 (imu)"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("node 100 (imu): profile imu needs object 0x2202:0 in a TPDO"),
              std::string::npos)
        << what;
  }
  image.Add(0x2202, 0);
  EXPECT_NE(imu->make({config, image, 1e9, "the map"}), nullptr);
}

TEST_F(CanBackendRigTest, StartUpEnablesEveryDriveAndTheStateComesBack) {
  EXPECT_EQ(Run(3, false), hal::IoStatus::kOk);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kNone);
  // With torque on, every drive walks the enable sequence (a few cycles each).
  Run(12);
  hal::HealthReport h;
  f_->backend_->ReadHealth(&h);
  ASSERT_EQ(h.num_devices, 24);
  for (int i = 0; i < h.num_devices; ++i) {
    EXPECT_EQ(h.devices[static_cast<std::size_t>(i)].state, hal::DeviceHealth::kEnabled)
        << f_->map_.devices[static_cast<std::size_t>(i)].name;
  }
  EXPECT_EQ(h.num_buses, 8);
  EXPECT_GT(h.buses[0].tx_frames, 0);
  EXPECT_GT(h.buses[0].load, 0.1);
  // The TPDOs answering the last SYNC: the world after the rig's last step.
  ASSERT_EQ(f_->backend_->Read(f_->NowUs(), &f_->state_), hal::IoStatus::kOk);
  // The measured state is the rig's world, through counts, per-mille and the map's direction
  // and offset (the right wheels are mirrored, the knees offset by -0.5 rad).
  const hal::State& truth = f_->rig_->state();
  for (int j = 0; j < f_->backend_->num_joints(); ++j) {
    EXPECT_NEAR(f_->state_.joint_position(j), truth.joint_position(j), 1e-3) << j;
    EXPECT_NEAR(f_->state_.joint_velocity(j), truth.joint_velocity(j), 5e-3) << j;
  }
  EXPECT_NEAR(f_->state_.base_position_W.z(), truth.base_position_W.z(), 2e-4);
  EXPECT_NEAR(f_->state_.imu_orientation_WB.angularDistance(truth.imu_orientation_WB), 0.0, 1e-3);
}

TEST_F(CanBackendRigTest, TorqueCommandReachesTheJointWithItsDirection) {
  Run(15);
  const int rf_wheel = f_->DeviceIndex("rf_wheel");
  const auto j =
      static_cast<Eigen::Index>(f_->map_.devices[static_cast<std::size_t>(rf_wheel)].joint);
  f_->command_.joint_torque(j) = 5.0;  // N m, model sense; the drive counts the other way
  Run(3);
  EXPECT_NEAR(f_->state_.joint_torque(j), 5.0, 0.05);  // the drive's torque actual, scaled back
}

TEST_F(CanBackendRigTest, DriveFaultIsReportedWithTheNodeAndCode) {
  Run(15);
  Inject(rig::FaultAction::kDriveFault, "lf_wheel", 0x2310);
  int cycles = 0;
  while (f_->backend_->fault().kind == hal::FaultKind::kNone && cycles < 10) {
    Run(1);
    ++cycles;
  }
  const hal::FaultReport fault = f_->backend_->fault();
  EXPECT_EQ(fault.kind, hal::FaultKind::kDeviceFault);
  EXPECT_EQ(fault.device, f_->DeviceIndex("lf_wheel"));
  EXPECT_LE(cycles, 3);  // within 3 periods (docs/can.md, "Tests")
  Run(2);
  EXPECT_EQ(f_->backend_->fault().code, 0x2310u);  // the EMCY's code
  // The state itself stays usable: the daemon damps the other joints with it.
  EXPECT_EQ(Run(1), hal::IoStatus::kOk);
  // CLEAR_FAULT: a fault reset edge, then the drive comes back.
  f_->backend_->RequestFaultReset();
  Run(15);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kNone);
}

TEST_F(CanBackendRigTest, SilentNodeIsATimeoutAndTheStateUnusable) {
  Run(15);
  Inject(rig::FaultAction::kSilence, "lf_haa");
  const int cycles = CyclesUntilReadFails();
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kDeviceTimeout);
  EXPECT_EQ(f_->backend_->fault().device, f_->DeviceIndex("lf_haa"));
  EXPECT_LE(cycles, f_->map_.pdo_timeout_periods + 2);
}

// A frame on a node's id that does not decode: counted with its id and length, dropped; the
// node's TPDOs of the same SYNC still count, so one bad frame is no fault.
TEST_F(CanBackendRigTest, AMalformedFrameIsCountedAndDroppedWithoutAFault) {
  Run(15);
  const int d = f_->DeviceIndex("lf_haa");
  const hal::CanDeviceConfig& dev = f_->map_.devices[static_cast<std::size_t>(d)];
  hal::can::Frame pdo = MalformedTpdo1(dev);
  hal::can::Frame emcy;  // an EMCY has 8 bytes
  emcy.id = hal::canopen::EmcyCobId(dev.node_id);
  emcy.len = 2;
  f_->Inject(dev.bus, pdo);
  f_->Inject(dev.bus, emcy);
  EXPECT_EQ(Run(1), hal::IoStatus::kOk);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kNone);
  hal::HealthReport h;
  f_->backend_->ReadHealth(&h);
  const hal::DeviceReport& r = h.devices[static_cast<std::size_t>(d)];
  EXPECT_EQ(r.bad_frames, 2);
  EXPECT_EQ(r.last_bad_frame_id, emcy.id);
  EXPECT_EQ(r.last_bad_frame_len, 2);
  EXPECT_EQ(r.emcy_count, 0);
  for (int i = 0; i < h.num_devices; ++i) {
    if (i != d) {
      EXPECT_EQ(h.devices[static_cast<std::size_t>(i)].bad_frames, 0) << i;
    }
  }
}

// A node whose every TPDO is malformed has not answered: a timeout, as a silent node.
TEST_F(CanBackendRigTest, ANodeSendingOnlyMalformedPdosTimesOut) {
  Run(15);
  const int d = f_->DeviceIndex("lf_haa");
  const hal::CanDeviceConfig& dev = f_->map_.devices[static_cast<std::size_t>(d)];
  Inject(rig::FaultAction::kSilence, "lf_haa");
  int cycles = 1;
  for (; cycles <= 10; ++cycles) {
    f_->Inject(dev.bus, MalformedTpdo1(dev));
    if (Run(1) != hal::IoStatus::kOk) break;
  }
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kDeviceTimeout);
  EXPECT_EQ(f_->backend_->fault().device, d);
  EXPECT_LE(cycles, f_->map_.pdo_timeout_periods + 2);
  hal::HealthReport h;
  f_->backend_->ReadHealth(&h);
  EXPECT_EQ(h.devices[static_cast<std::size_t>(d)].bad_frames, cycles);
}

// A node that resets after operational (here by an NMT reset communication from elsewhere on
// the bus) has its default PDO mapping: the backend must not start it again as it is, even in
// the fault-reset window, or it would read the RPDOs with another layout.
TEST_F(CanBackendRigTest, ANodeThatResetsStaysPreoperationalAndFaulted) {
  Run(15);
  const int d = f_->DeviceIndex("lf_wheel");
  const hal::CanDeviceConfig& dev = f_->map_.devices[static_cast<std::size_t>(d)];
  f_->Inject(dev.bus, hal::canopen::MakeNmtCommand(hal::canopen::NmtCommand::kResetCommunication,
                                                   dev.node_id));
  EXPECT_LE(CyclesUntilReadFails(), 2);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kDeviceReset);
  EXPECT_EQ(f_->backend_->fault().device, d);
  f_->backend_->RequestFaultReset();
  const std::int64_t until = f_->NowUs() + 1'500'000;  // past the 1 s window
  while (f_->NowUs() < until) Run(1);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kDeviceReset);
  hal::HealthReport h;
  f_->backend_->ReadHealth(&h);
  EXPECT_EQ(h.devices[static_cast<std::size_t>(d)].state, hal::DeviceHealth::kPreoperational);
  EXPECT_EQ(h.devices[static_cast<std::size_t>(d)].resets, 1);
  bool preoperational = false;
  for (const std::string& line : f_->rig_->Report()) {
    preoperational = preoperational || line.rfind("node lf_wheel: NMT pre-operational", 0) == 0;
  }
  EXPECT_TRUE(preoperational) << ::testing::PrintToString(f_->rig_->Report());
}

TEST_F(CanBackendRigTest, BusOffStopsTheBusAndARestartBringsItBack) {
  Run(15);
  const int bus = f_->BusIndex("leg_rh");
  Inject(rig::FaultAction::kBusOff, "leg_rh");
  EXPECT_EQ(Run(1), hal::IoStatus::kError);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kBusOff);
  EXPECT_EQ(f_->backend_->fault().bus, bus);
  hal::HealthReport h;
  f_->backend_->ReadHealth(&h);
  const std::int64_t tx = h.buses[static_cast<std::size_t>(bus)].tx_frames;
  const std::int64_t tx_other = h.buses[0].tx_frames;
  Run(5);
  f_->backend_->ReadHealth(&h);
  EXPECT_EQ(h.buses[static_cast<std::size_t>(bus)].state,
            static_cast<std::int8_t>(hal::can::BusState::kBusOff));
  EXPECT_EQ(h.buses[static_cast<std::size_t>(bus)].tx_frames, tx);  // nothing sent while off
  EXPECT_GT(h.buses[0].tx_frames, tx_other);                        // the other buses go on
  Inject(rig::FaultAction::kRestart, "leg_rh");
  Run(3);
  f_->backend_->ReadHealth(&h);
  EXPECT_EQ(h.buses[static_cast<std::size_t>(bus)].state,
            static_cast<std::int8_t>(hal::can::BusState::kErrorActive));
}

TEST_F(CanBackendRigTest, StuckSensorNodeIsStale) {
  Run(15);
  Inject(rig::FaultAction::kStick, "imu");
  EXPECT_LE(CyclesUntilReadFails(), f_->map_.pdo_timeout_periods + 2);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kSensorStale);
  EXPECT_EQ(f_->backend_->fault().device, f_->DeviceIndex("imu"));
  Inject(rig::FaultAction::kUnstick, "imu");
  EXPECT_EQ(Run(2), hal::IoStatus::kOk);
}

TEST_F(CanBackendRigTest, LongBusOffFaultsItsDrivesAndAFaultResetRecoversThem) {
  Run(15);
  Inject(rig::FaultAction::kBusOff, "leg_lf");
  // Longer than the nodes' heartbeat timeout: they lose the master, fault and drop to
  // pre-operational (CiA 301 0x1029 default).
  const std::int64_t end = f_->NowUs() + (f_->map_.heartbeat_timeout_ms + 50) * 1000LL;
  while (f_->NowUs() < end) Run(1);
  Inject(rig::FaultAction::kRestart, "leg_lf");
  Run(5);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kDeviceTimeout);  // no PDOs (pre-op)
  // CLEAR_FAULT: NMT start for the pre-operational nodes (once their heartbeat says so), then
  // the fault reset edges; one request opens the window for both.
  f_->backend_->RequestFaultReset();
  const std::int64_t until = f_->NowUs() + 200000;
  while (f_->NowUs() < until && f_->backend_->fault().kind != hal::FaultKind::kNone) Run(1);
  Run(5);
  EXPECT_EQ(f_->backend_->fault().kind, hal::FaultKind::kNone)
      << "device " << f_->backend_->fault().device << "\n"
      << ::testing::PrintToString(f_->rig_->Report());
  hal::HealthReport h;
  f_->backend_->ReadHealth(&h);
  EXPECT_EQ(h.devices[static_cast<std::size_t>(f_->DeviceIndex("lf_wheel"))].state,
            hal::DeviceHealth::kEnabled);
}

TEST_F(CanBackendRigTest, DeadMasterFaultsTheDrivesByHeartbeat) {
  Run(15);
  // The daemon stops (no SYNC, no heartbeat); only the rig runs on.
  const std::int64_t end = f_->NowUs() + (f_->map_.heartbeat_timeout_ms + 50) * 1000LL;
  while (f_->NowUs() < end) {
    f_->clock_.Advance(2000);
    f_->rig_->Poll(f_->NowUs());
  }
  bool lost = false;
  for (const std::string& line : f_->log_) {
    lost = lost || line.find("lf_wheel: FAULT, master heartbeat lost") != std::string::npos;
  }
  EXPECT_TRUE(lost);
}

// Torque off (the daemon's STANDBY and FAULT): the drives disabled with their brakes, the
// hydraulic nodes in HOLD; the rig holds the joints and the robot stands, at 1 kHz and at the
// VM's 50 Hz (4 physics steps per SYNC).
class TorqueOffTest : public ::testing::TestWithParam<double> {};

TEST_P(TorqueOffTest, HeldJointsKeepTheRobotStanding) {
  CanRigFixture f({"control_period_s=" + std::to_string(GetParam())});
  f.backend_->Configure();
  f.backend_->Activate();
  const double z0 = f.rig_->state().base_position_W.z();
  for (int i = 0; i < static_cast<int>(2.0 / GetParam()); ++i) f.Cycle(false);  // 2 s
  EXPECT_NEAR(f.rig_->state().base_position_W.z(), z0, 0.03);
  // The explicit brake lets the robot creep at the VM's 5 ms physics step (docs/can.md, "The
  // rig", limits): the bound is loose there.
  EXPECT_LT(std::abs(f.rig_->state().base_velocity_W.z()), 0.05);
  EXPECT_LT(f.rig_->state().base_velocity_W.norm(), GetParam() < 0.005 ? 0.1 : 0.4);
  EXPECT_EQ(f.backend_->fault().kind, hal::FaultKind::kNone);
}

INSTANTIATE_TEST_SUITE_P(Rates, TorqueOffTest, ::testing::Values(0.001, 0.02));

TEST_F(CanBackendRigTest, TheTickAllocatesNothing) {
  if (!NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  Run(15);
  for (int i = 0; i < 50; ++i) {
    f_->AdvancePeriod();
    std::int64_t allocations = 0;
    {
      NoAllocGuard guard;
      f_->backend_->Read(f_->NowUs(), &f_->state_);
      if (i % 2 == 0) {
        f_->backend_->Write(f_->NowUs(), f_->command_);
      } else {
        f_->backend_->Idle(f_->NowUs());
      }
      hal::HealthReport h;
      f_->backend_->ReadHealth(&h);
      static_cast<void>(f_->backend_->fault());
      allocations = guard.count();
    }
    ASSERT_EQ(allocations, 0) << "cycle " << i;
    f_->rig_->Poll(f_->NowUs());  // the rig may allocate: it is not the tick
  }
}

}  // namespace
}  // namespace wbcd::test
