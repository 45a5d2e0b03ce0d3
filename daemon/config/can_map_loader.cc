// Loader of the CAN map. Each section has its own function; each value its range.

#include "daemon/config/can_map_loader.h"

#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "common/yaml_overrides.h"
#include "common/yaml_reader.h"
#include "hal/can/bus_load.h"
#include "hal/can_backend/can_profile.h"
#include "wbc/errors.h"

namespace wbcd {
namespace {

using wbc::ConfigError;

// "0x6041:0 u16": index, sub-index and type of one mapped object.
hal::PdoEntryConfig ParseEntry(const std::string& text, const std::string& where) {
  unsigned index = 0;
  unsigned sub = 0;
  char type[8] = {};
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%x:%u %7s%n", &index, &sub, type, &consumed) != 3 ||
      consumed != static_cast<int>(text.size()) || index > 0xFFFF || sub > 0xFF) {
    throw ConfigError(where + ": '" + text +
                      "' is not an object entry of the form \"0x6041:0 u16\"");
  }
  const std::string t = type;
  static const std::map<std::string, std::pair<int, bool>> kTypes = {
      {"u8", {8, false}},  {"i8", {8, true}},    {"u16", {16, false}},
      {"i16", {16, true}}, {"u32", {32, false}}, {"i32", {32, true}}};
  const auto it = kTypes.find(t);
  if (it == kTypes.end()) {
    throw ConfigError(where + ": '" + text + "': type '" + t +
                      "' is not one of u8, i8, u16, i16, u32, i32");
  }
  return {static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub),
          static_cast<std::uint8_t>(it->second.first), it->second.second};
}

struct ProfileLayout {
  std::vector<hal::PdoConfig> rpdos;
  std::vector<hal::PdoConfig> tpdos;
};

ProfileLayout ReadLayout(YamlReader r, bool fd_allowed) {
  ProfileLayout layout;
  for (const char* dir : {"rpdo", "tpdo"}) {
    for (int n = 1; n <= 4; ++n) {
      const std::string key = std::string(dir) + std::to_string(n);
      if (!r.Has(key)) continue;
      std::vector<int> lines;
      const std::vector<std::string> items = r.RequiredStringList(key, &lines);
      hal::PdoConfig pdo;
      pdo.number = n;
      for (std::size_t i = 0; i < items.size(); ++i) {
        pdo.entries.push_back(ParseEntry(
            items[i], r.file() + ":" + std::to_string(lines[i]) + ": " + r.path() + "." + key));
      }
      if (pdo.entries.empty()) r.Fail(key, "a PDO maps at least one object");
      const int max_bytes = fd_allowed ? 64 : 8;
      if (pdo.bytes() > max_bytes) {
        r.Fail(key, "maps " + std::to_string(pdo.bytes()) + " bytes; a PDO holds at most " +
                        std::to_string(max_bytes) + (fd_allowed ? "" : " (classical CAN)"));
      }
      (dir[0] == 'r' ? layout.rpdos : layout.tpdos).push_back(pdo);
    }
  }
  r.Finish();
  return layout;
}

hal::CanBusConfig ReadBus(YamlReader r) {
  hal::CanBusConfig bus;
  bus.name = r.RequiredString("name");
  bus.interface = r.RequiredString("interface");
  if (bus.interface.empty() || bus.interface.size() > 15) {
    r.Fail("interface", "'" + bus.interface + "' is not an interface name (1..15 characters)");
  }
  bus.bitrate_bps = r.RequiredDouble("bitrate", 1e4, 1e6);
  bus.fd = r.OptionalBool("fd", false);
  bus.data_bitrate_bps = r.OptionalDouble("data_bitrate", 0.0, 0.0, 8e6);
  if (!bus.fd && bus.data_bitrate_bps > 0.0) {
    r.Fail("data_bitrate", "needs fd: true (a data bit rate is a CAN FD setting)");
  }
  r.Finish();
  return bus;
}

// A joint node's scaling: the keys every joint has, then its profile's own.
void ReadJointScaling(YamlReader& d, const hal::CanProfile& profile, hal::JointScalingConfig* s) {
  s->counts_per_rad = d.RequiredDouble("counts_per_rad", 1.0, 1e9);
  s->direction = d.RequiredInt("direction", -1, 1);
  if (s->direction == 0) d.Fail("direction", "must be 1 or -1");
  s->offset_rad = d.OptionalDouble("offset_rad", 0.0, -2.0 * M_PI, 2.0 * M_PI);
  for (const hal::CanProfileKey& k : profile.keys) {
    s->*k.field = d.RequiredDouble(k.key, k.min, k.max);
  }
}

// One entry of devices: name, profile, bus, node id, the profile's PDO layout and keys.
hal::CanDeviceConfig ReadDevice(YamlReader& d, const hal::CanMap& map,
                                const std::map<std::string, int>& bus_index,
                                const std::vector<std::string>& profile_names,
                                const std::map<std::string, ProfileLayout>& layouts,
                                const std::map<std::string, int>& joint_index) {
  hal::CanDeviceConfig dev;
  dev.name = d.RequiredString("name");
  const std::string profile = d.RequiredChoice("profile", profile_names);
  dev.profile = hal::FindCanProfile(profile);
  const std::string bus = d.RequiredString("bus");
  const auto b = bus_index.find(bus);
  if (b == bus_index.end()) d.Fail("bus", "no bus named '" + bus + "' in buses");
  dev.bus = b->second;
  dev.node_id = static_cast<std::uint8_t>(d.RequiredInt("node", 1, 127));
  const auto layout = layouts.find(profile);
  if (layout == layouts.end()) d.Fail("profile", "profiles has no PDO layout for " + profile);
  dev.rpdos = layout->second.rpdos;
  dev.tpdos = layout->second.tpdos;
  for (const auto* list : {&dev.rpdos, &dev.tpdos}) {
    for (const hal::PdoConfig& p : *list) {
      if (p.bytes() > 8 && !map.buses[static_cast<std::size_t>(dev.bus)].fd) {
        d.Fail("bus", "profile " + profile + " has a " + std::to_string(p.bytes()) +
                          "-byte PDO, but bus '" + bus + "' is not CAN FD");
      }
    }
  }
  if (dev.profile->joint) {
    const auto j = joint_index.find(dev.name);
    if (j == joint_index.end()) d.Fail("name", "'" + dev.name + "' is not a joint of robot.joints");
    dev.joint = j->second;
    ReadJointScaling(d, *dev.profile, &dev.scaling);
  } else if (dev.name != profile) {
    d.Fail("name", "the " + profile + " node must be named '" + profile + "'");
  }
  return dev;
}

}  // namespace

hal::CanMap LoadCanMap(const std::string& path, const std::vector<std::string>& joints,
                       const std::vector<std::string>& overrides) {
  YamlReader root = overrides.empty()
                        ? YamlReader::FromFile(path, nullptr)
                        : YamlReader(LoadWithOverrides(path, overrides), path, "", nullptr);
  hal::CanMap map;
  map.source = path;
  const int version = root.RequiredInt("version", 1, 1000);
  if (version != 1) root.Fail("version", "version " + std::to_string(version) + " is not 1");
  map.bus_load_ceiling = root.OptionalDouble("bus_load_ceiling", 0.7, 0.05, 1.0);
  {
    YamlReader hb = root.RequiredMap("heartbeat");
    map.master_heartbeat_ms = hb.RequiredInt("master_ms", 1, 1000);
    map.node_heartbeat_ms = hb.RequiredInt("node_ms", 1, 1000);
    map.heartbeat_timeout_ms = hb.RequiredInt("timeout_ms", 2, 10000);
    if (map.heartbeat_timeout_ms <= map.master_heartbeat_ms ||
        map.heartbeat_timeout_ms <= map.node_heartbeat_ms) {
      hb.Fail("timeout_ms", "must exceed the heartbeat periods (a single late frame is no fault)");
    }
    hb.Finish();
  }
  map.pdo_timeout_periods = root.OptionalInt("pdo_timeout_periods", 3, 1, 1000);
  map.tpdo_wait_us = root.OptionalInt("tpdo_wait_us", 0, 0, 1000000);
  map.sdo_timeout_ms = root.OptionalInt("sdo_timeout_ms", 200, 1, 10000);
  map.enable_timeout_ms = root.OptionalInt("enable_timeout_ms", 500, 1, 10000);

  std::map<std::string, int> bus_index;
  for (YamlReader b : root.RequiredMapList("buses")) {
    const int line = b.LineOf("");
    hal::CanBusConfig bus = ReadBus(b);
    if (!bus_index.emplace(bus.name, static_cast<int>(map.buses.size())).second) {
      throw ConfigError(root.file() + ":" + std::to_string(line) + ": buses: bus '" + bus.name +
                        "' is defined twice");
    }
    map.buses.push_back(bus);
  }
  if (map.buses.empty()) root.Fail("buses", "the map has no bus");

  // The PDO layouts, one per registered profile (hal/can_backend/can_profiles.cc).
  std::map<std::string, ProfileLayout> layouts;
  std::vector<std::string> profile_names;
  YamlReader profiles = root.RequiredMap("profiles");
  for (const hal::CanProfile* p : hal::CanProfiles()) {
    profile_names.push_back(p->name);
    if (profiles.Has(p->name)) layouts[p->name] = ReadLayout(profiles.RequiredMap(p->name), true);
  }
  profiles.Finish();

  std::map<std::string, int> joint_index;
  for (std::size_t i = 0; i < joints.size(); ++i) joint_index[joints[i]] = static_cast<int>(i);
  std::set<std::string> names;
  std::set<std::pair<int, int>> bus_nodes;
  for (YamlReader d : root.RequiredMapList("devices")) {
    hal::CanDeviceConfig dev = ReadDevice(d, map, bus_index, profile_names, layouts, joint_index);
    if (!names.insert(dev.name).second) d.Fail("name", "device '" + dev.name + "' is listed twice");
    if (!bus_nodes.insert({dev.bus, dev.node_id}).second) {
      d.Fail("node", "node id " + std::to_string(dev.node_id) + " is used twice on bus '" +
                         map.buses[static_cast<std::size_t>(dev.bus)].name + "'");
    }
    d.Finish();
    map.devices.push_back(dev);
  }
  root.Finish();

  std::vector<int> nodes_of_joint(joints.size(), 0);
  for (const hal::CanDeviceConfig& dev : map.devices) {
    if (dev.joint >= 0) ++nodes_of_joint[static_cast<std::size_t>(dev.joint)];
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (nodes_of_joint[j] == 0) {
      throw ConfigError(path + ": devices: joint '" + joints[j] + "' has no node");
    }
  }
  // Every sensor profile has its node: the state must come over the bus.
  for (const hal::CanProfile* p : hal::CanProfiles()) {
    if (!p->joint && names.count(p->name) == 0) {
      throw ConfigError(path + ": devices: no '" + std::string(p->name) +
                        "' node (the state must come over the bus)");
    }
  }
  return map;
}

std::vector<double> BusLoads(const hal::CanMap& map, double period_s) {
  std::vector<double> loads;
  for (int b = 0; b < static_cast<int>(map.buses.size()); ++b) {
    const hal::CanBusConfig& bus = map.buses[static_cast<std::size_t>(b)];
    const hal::can::BitTiming timing{bus.bitrate_bps, bus.data_bitrate_bps};
    const std::vector<hal::can::FrameShape> frames = hal::CycleFrames(map, b);
    double load = hal::can::BusLoad(frames, period_s, timing);
    // Heartbeats (1 byte, classical) of the master and of every node, per period on average.
    int producers = 1;
    for (const hal::CanDeviceConfig& d : map.devices) producers += d.bus == b ? 1 : 0;
    const double hb_time = hal::can::FrameTimeS({1, false, false}, timing);
    load += hb_time / (map.master_heartbeat_ms * 1e-3) +
            (producers - 1) * hb_time / (map.node_heartbeat_ms * 1e-3);
    loads.push_back(load);
  }
  return loads;
}

void CheckBusLoad(const hal::CanMap& map, double period_s) {
  const std::vector<double> loads = BusLoads(map, period_s);
  for (std::size_t b = 0; b < loads.size(); ++b) {
    if (loads[b] > map.bus_load_ceiling) {
      std::ostringstream msg;
      msg.precision(3);
      msg << map.source << ": bus '" << map.buses[b].name << "' ("
          << map.buses[b].interface << ") would be loaded " << 100.0 * loads[b] << " % at "
          << 1.0 / period_s << " Hz, above the ceiling of " << 100.0 * map.bus_load_ceiling
          << " % (bus_load_ceiling): move nodes to another bus, use CAN FD, or lower the rate";
      throw ConfigError(msg.str());
    }
  }
}

}  // namespace wbcd
