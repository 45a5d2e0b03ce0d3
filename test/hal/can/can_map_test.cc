// The CAN map loader (daemon/config/can_map_loader.h) on config/can/towrisir.yaml and on broken
// copies of it, and the bus-load budget at the configured rate.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "daemon/config/can_map_loader.h"
#include "daemon/config/config.h"
#include "hal/can_backend/can_profile.h"
#include "wbc/errors.h"

namespace wbcd {
namespace {

const std::string kMap = std::string(WBCD_SOURCE_DIR) + "/config/can/towrisir.yaml";

std::vector<std::string> Joints() {
  return LoadConfig(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml").robot.joints;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The map with `from` replaced by `to` (which must occur), written to a temporary file.
std::string Variant(const std::string& from, const std::string& to) {
  std::string text = ReadFile(kMap);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + "/can_map_variant.yaml";
  std::ofstream(path) << text;
  return path;
}

// The map without the line that starts with `prefix`.
std::string WithoutLine(const std::string& prefix) {
  std::string text = ReadFile(kMap);
  const std::size_t at = text.find(prefix);
  EXPECT_NE(at, std::string::npos) << prefix;
  text.erase(at, text.find('\n', at) + 1 - at);
  const std::string path = ::testing::TempDir() + "/can_map_variant.yaml";
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadCanMap(path, Joints());
  } catch (const wbc::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CanMapTest, TheRobotMapLoads) {
  const hal::CanMap map = LoadCanMap(kMap, Joints());
  EXPECT_EQ(map.buses.size(), 8u);
  EXPECT_EQ(map.devices.size(), 24u);  // 22 joints, the IMU, the base position node
  int joints = 0;
  for (const hal::CanDeviceConfig& d : map.devices) joints += d.joint >= 0 ? 1 : 0;
  EXPECT_EQ(joints, 22);
  const hal::CanDeviceConfig& rf_wheel = map.devices[7];
  EXPECT_EQ(rf_wheel.name, "rf_wheel");
  EXPECT_EQ(rf_wheel.scaling.direction, -1.0);
  ASSERT_EQ(rf_wheel.tpdos.size(), 1u);
  EXPECT_EQ(rf_wheel.tpdos[0].entries[1].index, 0x6064);
  EXPECT_EQ(rf_wheel.tpdos[0].bytes(), 12);
}

TEST(CanMapTest, EveryBusIsWithinTheCeilingAt1kHz) {
  const hal::CanMap map = LoadCanMap(kMap, Joints());
  const std::vector<double> loads = BusLoads(map, 1e-3);
  for (std::size_t b = 0; b < loads.size(); ++b) {
    std::printf("bus %s: %.1f %% at 1 kHz\n", map.buses[b].name.c_str(), 100.0 * loads[b]);
    EXPECT_LT(loads[b], map.bus_load_ceiling) << map.buses[b].name;
    EXPECT_GT(loads[b], 0.0);
  }
  EXPECT_NO_THROW(CheckBusLoad(map, 1e-3));
}

TEST(CanMapTest, OverloadedBusIsRefusedNamingBusAndFigure) {
  // The same leg bus without CAN FD bit-rate switch: the leg's frames no longer fit.
  const hal::CanMap map =
      LoadCanMap(Variant("{name: leg_lf, interface: can0, bitrate: 1.0e6, fd: true, "
                         "data_bitrate: 5.0e6}",
                         "{name: leg_lf, interface: can0, bitrate: 1.0e6, fd: true}"),
                 Joints());
  try {
    CheckBusLoad(map, 1e-3);
    FAIL() << "an overloaded bus was accepted";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("leg_lf"), std::string::npos) << what;
    EXPECT_NE(what.find("can0"), std::string::npos) << what;
    EXPECT_NE(what.find("70 %"), std::string::npos) << what;
  }
  // At a quarter of the rate it fits.
  EXPECT_NO_THROW(CheckBusLoad(map, 4e-3));
}

TEST(CanMapTest, BrokenMapsNameWhatAndWhere) {
  EXPECT_NE(ErrorOf(Variant("pdo_timeout_periods:", "pdo_timeout_period:")).find("unknown"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Variant("name: lf_hfe, profile: hydraulic_joint, bus: leg_lf, node: 2",
                            "name: lf_hfe, profile: hydraulic_joint, bus: leg_lf, node: 1"))
                .find("node id 1 is used twice on bus 'leg_lf'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Variant("name: arm_6,", "name: arm_7,")).find("'arm_7' is not a joint"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Variant("\"0x6071:0 i16\"", "\"0x6071:0 i17\"")).find("i17"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Variant("bus: imu_bus, node: 100", "bus: nowhere, node: 100"))
                .find("no bus named 'nowhere'"),
            std::string::npos);
  // The IMU's two 8-byte TPDOs fit a classical bus; a 12-byte one does not.
  EXPECT_NE(ErrorOf(Variant("\"0x2202:0 u16\"]", "\"0x2202:0 u16\", \"0x2202:0 u32\"]"))
                .find("is not CAN FD"),
            std::string::npos);
  const std::string line = ErrorOf(Variant("direction: -1", "direction: 0"));
  EXPECT_NE(line.find("can_map_variant.yaml:"), std::string::npos) << line;  // file and line
  EXPECT_NE(line.find("must be 1 or -1"), std::string::npos) << line;
}

// The loader knows the profiles by the registry (hal/can_backend/can_profiles.cc): the names it
// accepts, each joint profile's own keys, and a node for every sensor profile.
TEST(CanMapTest, ProfilesComeFromTheRegistry) {
  const std::string unknown =
      ErrorOf(Variant("profile: imu, bus: imu_bus", "profile: lidar, bus: imu_bus"));
  for (const hal::CanProfile* p : hal::CanProfiles()) {
    EXPECT_NE(unknown.find(p->name), std::string::npos) << unknown;
  }
  // cia402_drive's own key (CanProfileKey) is required of a drive.
  const std::string key = ErrorOf(Variant(", rated_torque_nm: 3.0}", "}"));
  EXPECT_NE(key.find("rated_torque_nm"), std::string::npos) << key;
  const std::string sensor = ErrorOf(WithoutLine("  - {name: base_position,"));
  EXPECT_NE(sensor.find("no 'base_position' node"), std::string::npos) << sensor;
}

TEST(CanMapTest, EveryNodeHasARegisteredProfileAndEveryProfileIsUsed) {
  const hal::CanMap map = LoadCanMap(kMap, Joints());
  std::set<std::string> used;
  for (const hal::CanDeviceConfig& d : map.devices) {
    ASSERT_NE(d.profile, nullptr) << d.name;
    EXPECT_EQ(hal::FindCanProfile(d.profile->name), d.profile) << d.name;
    used.insert(d.profile->name);
  }
  EXPECT_EQ(used.size(), hal::CanProfiles().size());  // the IMU and base position included
}

TEST(CanMapTest, MissingJointNodeIsAnError) {
  const std::string path = WithoutLine("  - {name: arm_6,");
  EXPECT_NE(ErrorOf(path).find("joint 'arm_6' has no node"), std::string::npos) << ErrorOf(path);
}

}  // namespace
}  // namespace wbcd
