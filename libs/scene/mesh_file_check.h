// Checks of text mesh files before OpenMesh reads them: OpenMesh's OBJ and
// OFF readers index past their arrays on a face that names a vertex the
// file does not have, and stop silently at a "nan" coordinate. These checks
// turn both into one-line errors (internal to lm_scene).
#pragma once

#include <string>

namespace lm::scene {

/// Throws lm::Error("<path>: line N: <problem>") for a vertex line without
/// three numbers, a face with fewer than three corners or an index (v, vt
/// or vn, negative = relative) naming an element not defined before it;
/// lm::Error("<path>: mesh \"<stem>\": K vertices have NaN positions") (or
/// infinite) for non-finite coordinates.
void check_obj_file(const std::string& path, const std::string& bytes);

/// The same for an ASCII OFF file (its header counts, vertex and face
/// lines), and for a binary OFF file the same in OpenMesh's binary layout
/// (counts that fit in the file, faces of at least three corners that name
/// existing vertices; colour and n-dimensional variants are refused).
void check_off_file(const std::string& path, const std::string& bytes);

/// The header of a PLY file (ASCII or binary): "ply", a known format line,
/// then only comment, obj_info, element and property lines of known types up
/// to end_header; element counts that fit in the file (every entry takes at
/// least one byte). OpenMesh's PLY reader loops on a malformed header.
void check_ply_header(const std::string& path, const std::string& bytes);

}  // namespace lm::scene
