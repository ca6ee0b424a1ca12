// The one binary buffer a written glTF has (internal to lm_scene's writer;
// tests that hand-build glTF input take base64 from here): buffer views and
// accessors are appended to it and to the document's JSON; at the end it
// becomes the embedded base64 buffer of a .gltf or the BIN chunk of a .glb
// (glTF 2.0 §3.6, §4.4).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/error.h"
#include "scene/gltf_document.h"

namespace lm::scene {

struct GltfBuffer {
  std::string bytes;

  /// Pads `bytes` with zeros to a multiple of `to`.
  void align(std::size_t to);

  /// Appends `data` as a new buffer view of buffer 0 (8-byte aligned) to
  /// `j`'s bufferViews; `target` 0 = none, `stride` 0 = tightly packed.
  /// Returns the view's index.
  std::size_t add_view(Json& j, const std::string& data, int target = 0, int stride = 0);

  /// Appends an accessor (with its own view) holding the #rows×#cols
  /// `values` in `component_type`; `bounds` writes min/max as stored
  /// (required for POSITION). Returns the accessor's index.
  std::size_t add_accessor(Json& j, const Eigen::MatrixXd& values, int component_type, bool normalized, int target,
                           bool bounds);
};

/// The base64 text (RFC 4648, padded with '=') of `bytes`: a data URI's payload.
std::string base64(const std::string& bytes);

/// Drops the accessors nothing references and renumbers the references.
void prune_accessors(Json& j);

/// Keeps the referenced buffer views, copying their bytes from the buffers
/// as read (`in_buffers`) into `buffer`. Throws lm::Error naming `source`
/// when a view runs past its buffer.
void repack_views(Json& j, const std::vector<std::string>& in_buffers, GltfBuffer& buffer, const std::string& source);

/// Sets `j`'s buffers to the one buffer: embedded as base64 unless `binary`.
void write_buffer(Json& j, GltfBuffer& buffer, bool binary);

/// The most bytes a .glb may have: its header's lengths are uint32 (glTF 2.0 §4.4).
constexpr std::size_t kMaxGlbBytes = 0xFFFFFFFFu;

/// The size of the .glb of a JSON chunk and a BIN chunk (none when 0) of these
/// sizes, each padded to 4 bytes.
std::size_t glb_bytes(std::size_t json_bytes, std::size_t bin_bytes);

/// A scene too large for a .glb; the message names no file (write_scene adds it).
class GlbTooLarge : public Error {
 public:
  using Error::Error;
};

/// The .glb container (12-byte header, JSON chunk, BIN chunk) of `json` and
/// `bin`. Throws GlbTooLarge past kMaxGlbBytes.
std::string glb_container(const std::string& json, const std::string& bin);

/// Adds `name` to `j`'s extensionsUsed (once).
void add_extension_used(Json& j, const std::string& name);

/// Adds `name` to `j`'s extensionsRequired and extensionsUsed (once each).
void add_extension_required(Json& j, const std::string& name);

}  // namespace lm::scene
