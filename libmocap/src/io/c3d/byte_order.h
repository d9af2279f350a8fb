// Reading and writing the numbers of a C3D file in its processor's format (not installed):
// Intel little-endian IEEE, DEC little-endian integers with VAX F floats (16-bit words
// swapped, value x 4), MIPS/SGI big-endian IEEE.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "mocap/take/c3d_record.h"

namespace mocap::internal {

// Headers, parameter sections and data start on 512-byte blocks.
constexpr size_t kC3dBlockBytes = 512;

inline uint16_t LoadU16(const uint8_t* p, C3dProcessor proc) {
  return proc == C3dProcessor::kMips ? static_cast<uint16_t>((p[0] << 8) | p[1])
                                     : static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline int16_t LoadI16(const uint8_t* p, C3dProcessor proc) {
  return static_cast<int16_t>(LoadU16(p, proc));
}

inline float LoadF32(const uint8_t* p, C3dProcessor proc) {
  uint32_t bits = 0;
  switch (proc) {
    case C3dProcessor::kIntel:
      bits = static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
             (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
      break;
    case C3dProcessor::kMips:
      bits = (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
             (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
      break;
    case C3dProcessor::kDec: {
      // VAX F: the first 16-bit word holds sign, exponent and high fraction.
      bits = (static_cast<uint32_t>(p[1]) << 24) | (static_cast<uint32_t>(p[0]) << 16) |
             (static_cast<uint32_t>(p[3]) << 8) | static_cast<uint32_t>(p[2]);
      if ((bits & 0x7F800000u) == 0) return 0.0f;  // VAX exponent 0: zero
      float v;
      std::memcpy(&v, &bits, 4);
      return v * 0.25f;
    }
  }
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}

inline void StoreU16(uint8_t* p, uint16_t v, C3dProcessor proc) {
  if (proc == C3dProcessor::kMips) {
    p[0] = static_cast<uint8_t>(v >> 8);
    p[1] = static_cast<uint8_t>(v);
  } else {
    p[0] = static_cast<uint8_t>(v);
    p[1] = static_cast<uint8_t>(v >> 8);
  }
}
inline void StoreI16(uint8_t* p, int16_t v, C3dProcessor proc) {
  StoreU16(p, static_cast<uint16_t>(v), proc);
}

inline void StoreF32(uint8_t* p, float v, C3dProcessor proc) {
  uint32_t bits = 0;
  if (proc == C3dProcessor::kDec) v *= 4.0f;
  std::memcpy(&bits, &v, 4);
  switch (proc) {
    case C3dProcessor::kIntel:
      for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(bits >> (8 * i));
      break;
    case C3dProcessor::kMips:
      for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(bits >> (24 - 8 * i));
      break;
    case C3dProcessor::kDec:
      if (v == 0.0f) bits = 0;
      p[0] = static_cast<uint8_t>(bits >> 16);
      p[1] = static_cast<uint8_t>(bits >> 24);
      p[2] = static_cast<uint8_t>(bits);
      p[3] = static_cast<uint8_t>(bits >> 8);
      break;
  }
}

}  // namespace mocap::internal
