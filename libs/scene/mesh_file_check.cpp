#include "scene/mesh_file_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace lm::scene {
namespace {

struct NonFinite {
  long nan = 0, infinite = 0;
  void count(const double xyz[3]) {
    if (std::isnan(xyz[0]) || std::isnan(xyz[1]) || std::isnan(xyz[2])) ++nan;
    else if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) ++infinite;
  }
  void check(const std::string& path) const {
    const std::string label = "mesh \"" + std::filesystem::path(path).stem().string() + "\": ";
    if (nan > 0) throw Error(path, label + std::to_string(nan) + " vertices have NaN positions");
    if (infinite > 0) throw Error(path, label + std::to_string(infinite) + " vertices have infinite positions");
  }
};

// Three numbers (strtod also reads "nan" and "inf") from the start of `text`.
bool read_xyz(const char* text, double xyz[3]) {
  char* end = nullptr;
  for (int k = 0; k < 3; ++k) {
    xyz[k] = std::strtod(text, &end);
    if (end == text) return false;
    text = end;
  }
  return true;
}

[[noreturn]] void fail_line(const std::string& path, long line, const std::string& problem) {
  throw Error(path, "line " + std::to_string(line) + ": " + problem);
}

// One OBJ index ("7", "-1"): 1-based, negative counts back from the last defined.
void check_obj_index(const std::string& path, long line, const std::string& text, long defined, const char* what) {
  if (text.empty()) return;  // "1//3" leaves the texture index out
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0' || value == 0) fail_line(path, line, std::string("bad ") + what + " index \"" + text + "\"");
  const long index = value > 0 ? value : defined + value + 1;
  if (index < 1 || index > defined)
    fail_line(path, line, std::string(what) + " index " + std::to_string(value) + " out of range (" + std::to_string(defined) + " defined)");
}

// Numbers per vertex line of an OFF file whose header keyword is `keyword`
// ("OFF", "NOFF", "STNOFF", "4OFF", ...): x y z [w] [nx ny nz] [s t], not
// counting colours ("C": their count varies). n-dimensional vertices ("n")
// are refused, and so are colours in binary files.
int off_vertex_numbers(const std::string& path, std::string keyword, bool binary) {
  keyword = keyword.substr(0, keyword.rfind("OFF"));
  int numbers = 3;
  if (const auto st = keyword.find("ST"); st != std::string::npos) {
    numbers += 2;
    keyword.erase(st, 2);
  }
  for (const char c : keyword) {
    if (c == 'N') numbers += 3;
    else if (c == '4') numbers += 1;
    else if (c != 'C' || binary) throw Error(path, "unsupported OFF variant \"" + keyword + "OFF\"");
  }
  return numbers;
}

// How many numbers (strtod's reading) `text` starts with.
int leading_numbers(const char* text) {
  int count = 0;
  for (char* end = nullptr;; text = end, ++count) {
    std::strtod(text, &end);
    if (end == text) return count;
  }
}

// Binary OFF as OpenMesh reads it: after the header line, int32 vertex, face
// and edge counts in the machine's byte order (little-endian here), the
// vertices, then per face an int32 corner count and that many int32
// indices. OpenMesh allocates for the counts before reading and reads a
// face's corners past the end of the file, so every count must fit in the
// file and every index name a vertex.
void check_binary_off(const std::string& path, const std::string& bytes, const std::string& keyword,
                      std::size_t at) {
  auto read_int = [&](const char* what) {
    std::int32_t value;
    if (bytes.size() < at + sizeof value) throw Error(path, std::string("binary OFF ends before ") + what);
    std::memcpy(&value, bytes.data() + at, sizeof value);
    at += sizeof value;
    return value;
  };
  const std::int32_t nv = read_int("its counts"), nf = read_int("its counts");
  read_int("its counts");  // edges: unused
  if (nv < 0 || nf < 0) throw Error(path, "binary OFF has negative counts");
  const std::size_t vertex_bytes = std::size_t(off_vertex_numbers(path, keyword, true)) * 4;
  if (std::size_t(nv) * vertex_bytes + std::size_t(nf) * 16 > bytes.size() - at)
    throw Error(path, "binary OFF counts (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
                          " faces) need more bytes than the file has");
  at += std::size_t(nv) * vertex_bytes;
  for (std::int32_t f = 0; f < nf; ++f) {
    const std::int32_t corners = read_int("its faces");
    if (corners < 3 || std::size_t(corners) * 4 > bytes.size() - at)
      throw Error(path, "binary OFF face " + std::to_string(f) + " has " + std::to_string(corners) + " corners");
    for (std::int32_t k = 0; k < corners; ++k) {
      const std::int32_t index = read_int("its faces");
      if (index < 0 || index >= nv)
        throw Error(path, "binary OFF face " + std::to_string(f) + ": vertex index " + std::to_string(index) +
                              " out of range (" + std::to_string(nv) + " vertices)");
    }
  }
}

}  // namespace

void check_obj_file(const std::string& path, const std::string& bytes) {
  std::istringstream in(bytes);
  std::string text;
  long line = 0, v = 0, vt = 0, vn = 0;
  NonFinite non_finite;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream fields(text);
    std::string tag;
    fields >> tag;
    if (tag == "v") {
      double xyz[3];
      std::string rest;
      std::getline(fields, rest);
      if (!read_xyz(rest.c_str(), xyz)) fail_line(path, line, "a vertex needs three coordinates");
      non_finite.count(xyz);
      ++v;
    } else if (tag == "vt") {
      ++vt;
    } else if (tag == "vn") {
      ++vn;
    } else if (tag == "f") {
      std::string corner;
      int corners = 0;
      while (fields >> corner) {
        ++corners;
        std::vector<std::string> parts(1);
        for (const char c : corner) {
          if (c == '/') parts.emplace_back();
          else parts.back() += c;
        }
        if (parts[0].empty() || parts.size() > 3) fail_line(path, line, "bad face corner \"" + corner + "\"");
        check_obj_index(path, line, parts[0], v, "vertex");
        if (parts.size() > 1) check_obj_index(path, line, parts[1], vt, "texture coordinate");
        if (parts.size() > 2) check_obj_index(path, line, parts[2], vn, "normal");
      }
      if (corners < 3) fail_line(path, line, "a face needs at least three vertices");
    }
  }
  non_finite.check(path);
}

void check_off_file(const std::string& path, const std::string& bytes) {
  std::istringstream in(bytes);
  std::string text;
  long line = 0;
  // The next line that is not blank or a comment.
  auto next = [&](std::string& out) {
    while (std::getline(in, out)) {
      ++line;
      const auto start = out.find_first_not_of(" \t\r");
      if (start == std::string::npos || out[start] == '#') continue;
      out = out.substr(start);
      return true;
    }
    return false;
  };
  if (!next(text)) throw Error(path, "empty OFF file");
  if (text.find("BINARY") != std::string::npos) {
    const std::streamoff counts_at = in.tellg();
    check_binary_off(path, bytes, text.substr(0, text.find_first_of(" \t")),
                     counts_at < 0 ? bytes.size() : std::size_t(counts_at));
    return;
  }
  std::istringstream header(text);
  std::string keyword;
  header >> keyword;
  if (bytes.find('\0') != std::string::npos) throw Error(path, "NUL byte in an ASCII OFF file");
  // OpenMesh reads its own counts from a header it half-understands and
  // allocates for them (found by scripts/fuzz), so the header must be plain.
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0 ||
      keyword.find_first_not_of("STCN4n", 0) != keyword.size() - 3)
    fail_line(path, line, "not an OFF file (header \"" + keyword + "\")");
  // OpenMesh misreads counts written on the header line (found by
  // scripts/fuzz), so they must be on a line of their own, as it writes them.
  std::string rest;
  if (header >> rest) fail_line(path, line, "the vertex and face counts belong on the line after \"" + keyword + "\"");
  long nv = -1, nf = -1;
  if (!next(text)) throw Error(path, "no vertex and face counts");
  std::istringstream counts(text);
  if (!(counts >> nv >> nf)) fail_line(path, line, "bad vertex and face counts");
  if (nv < 0 || nf < 0) fail_line(path, line, "negative counts");
  const int numbers = off_vertex_numbers(path, keyword, false);
  NonFinite non_finite;
  for (long i = 0; i < nv; ++i) {
    if (!next(text)) throw Error(path, "ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    double xyz[3];
    if (!read_xyz(text.c_str(), xyz)) fail_line(path, line, "a vertex needs three coordinates");
    // OpenMesh reads numbers regardless of lines: a short vertex line shifts
    // every later read (it then took a digit string for a corner count).
    if (leading_numbers(text.c_str()) < numbers)
      fail_line(path, line, "a \"" + keyword + "\" vertex needs " + std::to_string(numbers) + " numbers");
    non_finite.count(xyz);
  }
  for (long f = 0; f < nf; ++f) {
    if (!next(text)) throw Error(path, "ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    std::istringstream face(text);
    long n = 0;
    if (!(face >> n) || n < 3) fail_line(path, line, "a face needs at least three vertices");
    for (long k = 0; k < n; ++k) {
      long index = -1;
      if (!(face >> index)) fail_line(path, line, "face has fewer indices than it says");
      if (index < 0 || index >= nv)
        fail_line(path, line, "vertex index " + std::to_string(index) + " out of range (" + std::to_string(nv) + " vertices)");
    }
  }
  non_finite.check(path);
}

namespace {

bool is_ply_type(const std::string& type) {
  static const char* types[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  for (const char* known : types)
    if (type == known) return true;
  return false;
}

void check_ply_header_line(const std::string& path, long number, const std::string& line, std::size_t file_size,
                           bool& after_element) {
  std::istringstream words(line);
  std::string keyword;
  words >> keyword;
  if (keyword == "comment" || keyword == "obj_info") return;
  if (keyword == "element") {
    std::string name, count, extra;
    words >> name >> count;
    char* end = nullptr;
    const unsigned long long n = std::strtoull(count.c_str(), &end, 10);
    if (name.empty() || count.empty() || end != count.c_str() + count.size() || count[0] == '-' || (words >> extra))
      fail_line(path, number, "malformed PLY element \"" + line + "\"");
    if (n > file_size) fail_line(path, number, "PLY element " + name + " has more entries than the file has bytes");
    after_element = true;
    return;
  }
  if (keyword == "property") {
    if (!after_element) fail_line(path, number, "PLY property before any element");
    std::string type, name;
    words >> type;
    if (type == "list") {
      std::string count_type, item_type;
      words >> count_type >> item_type >> name;
      if (!is_ply_type(count_type) || !is_ply_type(item_type) || name.empty())
        fail_line(path, number, "malformed PLY list property \"" + line + "\"");
      return;
    }
    words >> name;
    if (!is_ply_type(type) || name.empty()) fail_line(path, number, "malformed PLY property \"" + line + "\"");
    return;
  }
  fail_line(path, number, "unknown PLY header line \"" + line + "\"");
}

}  // namespace

void check_ply_header(const std::string& path, const std::string& bytes) {
  std::istringstream in(bytes);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) throw Error(path, "not a PLY file");
  auto next_line = [&] {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line() || (line != "format ascii 1.0" && line != "format binary_little_endian 1.0" &&
                       line != "format binary_big_endian 1.0"))
    fail_line(path, 2, "unknown PLY format line");
  bool after_element = false;
  for (long number = 3; next_line(); ++number) {
    if (line == "end_header") return;
    // OpenMesh splits header words at other control bytes than we do (a NUL or
    // a vertical tab made it loop; found by scripts/fuzz).
    if (std::any_of(line.begin(), line.end(), [](char c) { return c != '\t' && (unsigned char)(c) < 0x20; }))
      fail_line(path, number, "control byte in the PLY header");
    check_ply_header_line(path, number, line, bytes.size(), after_element);
  }
  throw Error(path, "PLY header has no end_header");
}

}  // namespace lm::scene
