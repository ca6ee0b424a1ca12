// glTF accessor element formats (glTF 2.0 §3.6.2): component types, sizes,
// and the normalised-integer encodings (§3.11), shared by reader and writer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

namespace lm::scene::gltf {

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

inline int component_size(int component_type) {
  switch (component_type) {
    case kByte:
    case kUnsignedByte: return 1;
    case kShort:
    case kUnsignedShort: return 2;
    case kUnsignedInt:
    case kFloat: return 4;
    default: return 0;
  }
}

/// Components of an accessor type ("SCALAR", "VEC2", ..., "MAT4"); 0 if unknown.
inline int component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

inline const char* type_name(int components) {
  switch (components) {
    case 1: return "SCALAR";
    case 2: return "VEC2";
    case 3: return "VEC3";
    case 4: return "VEC4";
    case 9: return "MAT3";
    case 16: return "MAT4";
    default: return "";
  }
}

/// One component at `p` as a double, decoded as glTF defines normalised integers.
inline double decode(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case kByte: {
      const double c = static_cast<int8_t>(*p);
      return normalized ? std::max(c / 127.0, -1.0) : c;
    }
    case kUnsignedByte: return normalized ? *p / 255.0 : *p;
    case kShort: {
      int16_t c;
      std::memcpy(&c, p, 2);
      return normalized ? std::max(c / 32767.0, -1.0) : c;
    }
    case kUnsignedShort: {
      uint16_t c;
      std::memcpy(&c, p, 2);
      return normalized ? c / 65535.0 : c;
    }
    case kUnsignedInt: {
      uint32_t c;
      std::memcpy(&c, p, 4);
      return c;
    }
    default: {
      float c;
      std::memcpy(&c, p, 4);
      return c;
    }
  }
}

/// Writes `value` at `p` in the component type (the inverse of decode, rounding).
inline void encode(double value, unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case kByte: {
      const auto c = static_cast<int8_t>(std::lround(normalized ? value * 127.0 : value));
      std::memcpy(p, &c, 1);
      return;
    }
    case kUnsignedByte: *p = static_cast<uint8_t>(std::lround(normalized ? value * 255.0 : value)); return;
    case kShort: {
      const auto c = static_cast<int16_t>(std::lround(normalized ? value * 32767.0 : value));
      std::memcpy(p, &c, 2);
      return;
    }
    case kUnsignedShort: {
      const auto c = static_cast<uint16_t>(std::lround(normalized ? value * 65535.0 : value));
      std::memcpy(p, &c, 2);
      return;
    }
    case kUnsignedInt: {
      const auto c = static_cast<uint32_t>(std::llround(value));
      std::memcpy(p, &c, 4);
      return;
    }
    default: {
      const auto c = static_cast<float>(value);
      std::memcpy(p, &c, 4);
      return;
    }
  }
}

/// True when `value` survives encode then decode unchanged.
inline bool is_exact(double value, int component_type, bool normalized) {
  unsigned char bytes[4];
  if (!std::isfinite(value)) return component_type == kFloat;
  if (component_type != kFloat) {
    const double scale = !normalized                            ? 1.0
                         : component_type == kByte              ? 127.0
                         : component_type == kUnsignedByte      ? 255.0
                         : component_type == kShort             ? 32767.0
                         : component_type == kUnsignedShort     ? 65535.0
                                                                : 1.0;
    const double lo = component_type == kByte ? -128 : component_type == kShort ? -32768 : 0;
    const double hi = component_type == kByte          ? 127
                      : component_type == kUnsignedByte ? 255
                      : component_type == kShort        ? 32767
                      : component_type == kUnsignedShort ? 65535
                                                          : 4294967295.0;
    const double raw = value * scale;
    if (raw < lo - 0.5 || raw > hi + 0.5) return false;
  }
  encode(value, bytes, component_type, normalized);
  return decode(bytes, component_type, normalized) == value;
}

}  // namespace lm::scene::gltf
