#pragma once
// SDO protocol constants shared by the client (hal/canopen/sdo_client.h) and the rig's server
// (sim_backend/rig/sdo_server.h): command specifiers, abort codes (CiA 301 section 7.2.4.3) and
// the abort frame. noexcept, allocation-free.

#include <cstdint>

#include "hal/can/frame.h"

namespace hal::canopen {

inline constexpr std::uint8_t kSdoLength = 8;  ///< every SDO frame is 8 bytes [bytes]
inline constexpr int kSdoExpeditedMax = 4;     ///< bytes an expedited transfer carries
inline constexpr int kSdoSegmentMax = 7;       ///< bytes one segment carries

/// Client command specifiers (bits 7..5 of byte 0, client -> server).
inline constexpr std::uint8_t kSdoCcsDownloadSegment = 0;
inline constexpr std::uint8_t kSdoCcsInitiateDownload = 1;
inline constexpr std::uint8_t kSdoCcsInitiateUpload = 2;
inline constexpr std::uint8_t kSdoCcsUploadSegment = 3;
inline constexpr std::uint8_t kSdoCsAbort = 4;  ///< both directions
/// Server command specifiers (server -> client).
inline constexpr std::uint8_t kSdoScsUploadSegment = 0;
inline constexpr std::uint8_t kSdoScsDownloadSegment = 1;
inline constexpr std::uint8_t kSdoScsInitiateUpload = 2;
inline constexpr std::uint8_t kSdoScsInitiateDownload = 3;

/// The common abort codes of CiA 301 table 22.
inline constexpr std::uint32_t kSdoAbortToggleBit = 0x05030000;
inline constexpr std::uint32_t kSdoAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kSdoAbortCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kSdoAbortOutOfMemory = 0x05040005;
inline constexpr std::uint32_t kSdoAbortUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kSdoAbortWriteOnly = 0x06010001;  ///< read of a write-only object
inline constexpr std::uint32_t kSdoAbortReadOnly = 0x06010002;   ///< write of a read-only object
inline constexpr std::uint32_t kSdoAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kSdoAbortCannotMap = 0x06040041;
inline constexpr std::uint32_t kSdoAbortPdoLength = 0x06040042;
inline constexpr std::uint32_t kSdoAbortLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kSdoAbortNoSubIndex = 0x06090011;
inline constexpr std::uint32_t kSdoAbortValueRange = 0x06090030;
inline constexpr std::uint32_t kSdoAbortGeneral = 0x08000000;
inline constexpr std::uint32_t kSdoAbortDeviceState = 0x08000022;

/// The text of an abort code (a static string; "unknown abort code" for others).
const char* SdoAbortText(std::uint32_t code) noexcept;

/// An abort transfer frame [0x80, index LE, sub, code LE] on `cob_id`.
hal::can::Frame MakeSdoAbort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t code) noexcept;

}  // namespace hal::canopen
