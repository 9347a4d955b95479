// ropecage/transport/wire.hpp — checked decoding of every ropecage LCM type.
//
// lcm-gen's C++ decoders trust the bytes: they resize every array to its
// encoded count before looking at the buffer, and a string length of −2^31
// or a count above 2^29 reads or allocates out of bounds. So every message
// is walked here first, by hand, in the LCM wire format (an 8-byte
// fingerprint, then the fields in declaration order, big-endian; arrays
// after the int32 field that counts them; strings as an int32 length that
// includes the NUL, then the bytes; nested structs without fingerprint):
// every count and length is checked against the bytes left and against the
// limits below, in 64-bit arithmetic, in O(size) — before anything is
// allocated. After the generated decoder ran, checkDecoded() checks the
// sizes are consistent and every floating-point value is finite where the
// type says it must be.
//
// Each function returns "" when the message is fine, or the reason, naming
// the type and the field ("ring_set_t.rings[3].num_points = 2147483647
// needs 1717986918 bytes, 412 left").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "ropecage/depth_frame_t.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/header_t.hpp"
#include "ropecage/mesh_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/pose_t.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/stage_status_t.hpp"

namespace ropecage::transport {

/// Sane limits on what one message may claim, whatever the bytes left.
struct WireLimits {
  std::int64_t max_message_bytes = std::int64_t{1} << 30;  ///< 1 GiB: more is not a ropecage message
  std::int64_t max_string_bytes = std::int64_t{1} << 24;   ///< 16 MiB per string (details_json included)
  std::int64_t max_elements = std::int64_t{1} << 26;       ///< per array count (pixels, points, vertices, rings)
  std::int32_t max_objects = 10000;                        ///< objects of one frame (mesh_t, stage_status_t num_objects)
};
inline constexpr WireLimits kWireLimits{};

/// Walks the encoded bytes of one message (fingerprint included).
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::header_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::pose_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::depth_frame_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::point_cloud_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::mesh_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::ring_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::ring_set_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::grasp_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::grasp_set_t*);
std::string checkEncoded(const std::uint8_t* data, std::size_t size, const ropecage::stage_status_t*);

/// Checks a decoded message: array sizes equal their counts, nested sizes
/// (3 coordinates, 2 edge ends), finite values where the field requires them.
std::string checkDecoded(const ropecage::header_t& m);
std::string checkDecoded(const ropecage::pose_t& m);
std::string checkDecoded(const ropecage::depth_frame_t& m);
std::string checkDecoded(const ropecage::point_cloud_t& m);
std::string checkDecoded(const ropecage::mesh_t& m);
std::string checkDecoded(const ropecage::ring_t& m);
std::string checkDecoded(const ropecage::ring_set_t& m);
std::string checkDecoded(const ropecage::grasp_t& m);
std::string checkDecoded(const ropecage::grasp_set_t& m);
std::string checkDecoded(const ropecage::stage_status_t& m);

/// checkEncoded, the generated decoder (which must consume every byte),
/// then (unless `check_values` is false) checkDecoded. Returns "" and fills
/// `out`, or the reason.
template <class T>
std::string decodeChecked(const std::uint8_t* data, std::size_t size, T* out, bool check_values = true) {
  std::string why = checkEncoded(data, size, static_cast<const T*>(nullptr));
  if (!why.empty()) return why;
  const int n = out->decode(data, 0, static_cast<int>(size));
  if (n < 0 || static_cast<std::size_t>(n) != size)
    return std::string(T::getTypeName()) + ": the generated decoder rejected " + std::to_string(size) + " bytes";
  return check_values ? checkDecoded(*out) : std::string();
}

}  // namespace ropecage::transport
