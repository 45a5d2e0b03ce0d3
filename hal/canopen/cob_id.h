#pragma once
// The pre-defined connection set of CiA 301 (section 7.3.5): the default COB-ID of every
// communication object, derived from the node id. All constexpr, usable in the tick.

#include <cstdint>

namespace hal::canopen {

/// A CANopen node id. Valid nodes are 1..127; 0 addresses all nodes in an NMT command.
using NodeId = std::uint8_t;

inline constexpr NodeId kMinNodeId = 1;
inline constexpr NodeId kMaxNodeId = 127;
inline constexpr NodeId kBroadcastNodeId = 0;  ///< NMT "all nodes"

constexpr bool IsValidNodeId(int node) noexcept { return node >= kMinNodeId && node <= kMaxNodeId; }

inline constexpr std::uint32_t kNmtCobId = 0x000;   ///< NMT module control (master -> nodes)
inline constexpr std::uint32_t kSyncCobId = 0x080;  ///< SYNC (object 0x1005)
inline constexpr std::uint32_t kEmcyBase = 0x080;   ///< EMCY (object 0x1014) + node
inline constexpr std::uint32_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};  ///< node -> master
inline constexpr std::uint32_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};  ///< master -> node
inline constexpr std::uint32_t kSdoResponseBase = 0x580;  ///< SDO server -> client + node
inline constexpr std::uint32_t kSdoRequestBase = 0x600;   ///< SDO client -> server + node
inline constexpr std::uint32_t kHeartbeatBase = 0x700;    ///< heartbeat / boot-up + node

/// PDO COB-ID flag bits (sub 1 of 0x1400+ / 0x1800+): bit 31 set = PDO not valid (disabled).
inline constexpr std::uint32_t kPdoCobIdInvalid = 0x80000000u;

constexpr std::uint32_t EmcyCobId(NodeId node) noexcept { return kEmcyBase + node; }
/// `pdo` is 1..4.
constexpr std::uint32_t TpdoCobId(int pdo, NodeId node) noexcept {
  return kTpdoBase[(pdo - 1) & 3] + node;
}
/// `pdo` is 1..4.
constexpr std::uint32_t RpdoCobId(int pdo, NodeId node) noexcept {
  return kRpdoBase[(pdo - 1) & 3] + node;
}
constexpr std::uint32_t SdoResponseCobId(NodeId node) noexcept { return kSdoResponseBase + node; }
constexpr std::uint32_t SdoRequestCobId(NodeId node) noexcept { return kSdoRequestBase + node; }
constexpr std::uint32_t HeartbeatCobId(NodeId node) noexcept { return kHeartbeatBase + node; }

/// What a standard identifier is in the pre-defined connection set.
enum class CobFunction : std::uint8_t {
  kNmt,
  kSync,
  kEmcy,
  kTpdo,  ///< `pdo` says which (1..4)
  kRpdo,
  kSdoResponse,
  kSdoRequest,
  kHeartbeat,
  kUnknown,  ///< not part of the pre-defined set (or node id 0 where one is needed)
};

struct CobIdInfo {
  CobFunction function = CobFunction::kUnknown;
  NodeId node = 0;  ///< 1..127 for per-node objects, 0 for NMT and SYNC
  int pdo = 0;      ///< 1..4 for kTpdo / kRpdo
};

/// Classifies a standard (11-bit) identifier by the pre-defined connection set.
constexpr CobIdInfo ClassifyCobId(std::uint32_t id) noexcept {
  if (id == kNmtCobId) return {CobFunction::kNmt, 0, 0};
  if (id == kSyncCobId) return {CobFunction::kSync, 0, 0};
  if (id > 0x7FF) return {};
  const std::uint32_t base = id & 0x780;
  const auto node = static_cast<NodeId>(id & 0x7F);
  if (node == 0) return {};
  switch (base) {
    case 0x080:
      return {CobFunction::kEmcy, node, 0};
    case 0x180:
    case 0x280:
    case 0x380:
    case 0x480:
      return {CobFunction::kTpdo, node, static_cast<int>((base - 0x180) / 0x100) + 1};
    case 0x200:
    case 0x300:
    case 0x400:
    case 0x500:
      return {CobFunction::kRpdo, node, static_cast<int>((base - 0x200) / 0x100) + 1};
    case 0x580:
      return {CobFunction::kSdoResponse, node, 0};
    case 0x600:
      return {CobFunction::kSdoRequest, node, 0};
    case 0x700:
      return {CobFunction::kHeartbeat, node, 0};
    default:
      return {};
  }
}

}  // namespace hal::canopen
