// Content hashes that tie an intermediate file to the inputs that made it
// (recorded in EXR headers and glTF extras).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace lm {

/// 64-bit FNV-1a of a byte string.
std::uint64_t fnv1a64(std::string_view bytes);

/// FNV-1a of a file's bytes as 16 hex digits; throws lm::Error when it cannot be read.
std::string file_hash(const std::string& path);

/// A 64-bit integer as 16 lowercase hex digits.
std::string hex64(std::uint64_t value);

}  // namespace lm
