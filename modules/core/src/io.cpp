// ropecage/core/io.cpp — mesh loading through CGAL's polygon-soup readers.
//
// CGAL's readers are not safe on every bad input (checked by experiment with
// CGAL 5.5): the OFF reader resizes its arrays to the header counts and each
// polygon to its corner count (a corrupt count allocates gigabytes), the PLY
// reader does the same with list counts, the OBJ reader accepts index 0 and
// one-past-the-end indices, the STL reader returns "success" with 0 faces on
// text that is not STL, and every reader fails without saying why on "nan" or
// "inf" text. So each file is first scanned by a small format checker here,
// which never allocates from a count read in the file and reports the first
// problem with its position; only then does CGAL read it, and the result is
// checked again (finite coordinates, indices in range, ≥ 3 corners).
#include "ropecage/core/io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <unordered_map>

namespace ropecage::core {
namespace {

namespace fs = std::filesystem;
using Point = CGAL::Epick::Point_3;

const char* const kSupported = ".off, .obj, .ply, .stl";

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path + ": " + what); }

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// A token safe to quote in a message (non-printable bytes replaced, length capped).
std::string quote(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (out.size() >= 24) {
      out += "...";
      break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    out += (u >= 32 && u < 127) ? c : '?';
  }
  return "'" + out + "'";
}

bool parseDouble(const std::string& tok, double& x) {
  if (tok.empty()) return false;
  const char* b = tok.c_str();
  char* e = nullptr;
  x = std::strtod(b, &e);  // overflow gives ±inf, caught as non-finite by the caller
  return e != b && *e == '\0';
}

bool parseInt(const std::string& tok, long long& v) {
  if (tok.empty()) return false;
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  v = std::strtoll(b, &e, 10);
  return e != b && *e == '\0' && errno != ERANGE;
}

std::vector<std::string> splitTokens(const std::string& line) {
  std::vector<std::string> t;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= n) break;
    std::size_t j = i;
    while (j < n && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    t.push_back(line.substr(i, j - i));
    i = j;
  }
  return t;
}

/// Iterates over the lines of a text, stripping '#' comments and skipping blank lines.
class LineReader {
 public:
  explicit LineReader(const std::string& text, bool strip_comments = true)
      : text_(text), strip_(strip_comments) {}
  /// Next non-blank line as tokens; false at the end of the text.
  bool next(std::vector<std::string>& tokens) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string::npos) end = text_.size();
      std::string line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_no_;
      if (strip_) {
        const std::size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
      }
      tokens = splitTokens(line);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  int lineNumber() const { return line_no_; }
  std::size_t position() const { return std::min(pos_, text_.size()); }

 private:
  const std::string& text_;
  bool strip_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
};

std::string nonFinite(long long vertex) {
  return "vertex " + std::to_string(vertex) + " has a non-finite coordinate";
}
std::string outOfRange(long long face, long long vertex, long long nv) {
  return "face " + std::to_string(face) + " refers to vertex " + std::to_string(vertex) + " but the file has " +
         std::to_string(nv) + " vertices";
}
std::string tooFewCorners(long long face, long long corners) {
  return "face " + std::to_string(face) + " has " + std::to_string(corners) +
         " corners (a polygon needs at least 3)";
}
const char* const kNoFaces = "the file has no faces";

// ---------------------------------------------------------------- OFF ----

void checkOFF(const std::string& path, const std::string& text) {
  LineReader lines(text);
  std::vector<std::string> tok;
  if (!lines.next(tok)) fail(path, "not an OFF file: no header (only blanks or comments)");
  std::size_t k = 0;
  const std::string& kw = tok[0];
  long long dummy;
  if (kw.size() >= 3 && kw.compare(kw.size() - 3, 3, "OFF") == 0) {
    const std::string prefix = kw.substr(0, kw.size() - 3);
    if (prefix.find_first_not_of("STCN4n") != std::string::npos)
      fail(path, "not an OFF file: unknown header keyword " + quote(kw));
    if (prefix.find_first_of("4n") != std::string::npos)
      fail(path, "only 3-D OFF files are supported (header " + quote(kw) + ")");
    k = 1;
    if (k < tok.size() && tok[k] == "BINARY")
      fail(path, "binary OFF is not supported (save it as ASCII OFF or as PLY)");
  } else if (!parseInt(kw, dummy)) {
    fail(path, "not an OFF file: expected an 'OFF' header, found " + quote(kw));
  }
  std::vector<std::string> counts(tok.begin() + static_cast<std::ptrdiff_t>(k), tok.end());
  if (counts.empty()) {
    if (!lines.next(tok)) fail(path, "OFF header has no vertex/face counts");
    counts = tok;
  }
  long long nv = -1, nf = -1;
  if (counts.size() < 2 || !parseInt(counts[0], nv) || !parseInt(counts[1], nf) || nv < 0 || nf < 0)
    fail(path, "invalid OFF header: expected vertex, face and edge counts, found " + quote(counts[0]));
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next(tok))
      fail(path, "file ends after " + std::to_string(i) + " of the " + std::to_string(nv) +
                     " vertices declared in the header");
    double x[3];
    if (tok.size() < 3 || !parseDouble(tok[0], x[0]) || !parseDouble(tok[1], x[1]) || !parseDouble(tok[2], x[2]))
      fail(path, "vertex " + std::to_string(i) + " (line " + std::to_string(lines.lineNumber()) +
                     "): cannot parse 3 coordinates from " + quote(tok[0] + (tok.size() > 1 ? " " + tok[1] : "")));
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) fail(path, nonFinite(i));
  }
  if (nf == 0) fail(path, kNoFaces);
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(tok))
      fail(path, "file ends after " + std::to_string(f) + " of the " + std::to_string(nf) +
                     " faces declared in the header");
    long long n;
    if (!parseInt(tok[0], n))
      fail(path, "face " + std::to_string(f) + " (line " + std::to_string(lines.lineNumber()) +
                     "): cannot parse the corner count " + quote(tok[0]));
    if (n < 3) fail(path, tooFewCorners(f, n));
    if (static_cast<long long>(tok.size()) - 1 < n)
      fail(path, "face " + std::to_string(f) + " (line " + std::to_string(lines.lineNumber()) + "): expected " +
                     std::to_string(n) + " vertex indices, found " + std::to_string(tok.size() - 1));
    for (long long c = 1; c <= n; ++c) {
      long long v;
      if (!parseInt(tok[c], v))
        fail(path, "face " + std::to_string(f) + " (line " + std::to_string(lines.lineNumber()) +
                       "): cannot parse vertex index " + quote(tok[c]));
      if (v < 0 || v >= nv) fail(path, outOfRange(f, v, nv));
    }
  }
}

// ---------------------------------------------------------------- OBJ ----

// Statements CGAL's OBJ reader skips (anything else makes it fail).
const std::set<std::string> kObjIgnored = {
    "vt", "vn", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp", "mtllib",
    "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat", "con", "curv", "curv2",
    "surf", "parm", "trim", "hole", "scrv", "sp", "end", "surf_1", "q0_1", "q1_1", "curv2d_1", "surf_2", "q0_2",
    "q1_2", "curv2d_2", "bsp", "bzp", "cdc", "cdp", "res"};

void checkOBJ(const std::string& path, const std::string& text) {
  LineReader lines(text, /*strip_comments=*/false);
  std::vector<std::string> tok;
  long long nv = 0, nf = 0;
  long long max_index = 0, max_face = -1;
  while (lines.next(tok)) {
    const std::string& s = tok[0];
    if (s == "v") {
      double x[3];
      if (tok.size() < 4 || !parseDouble(tok[1], x[0]) || !parseDouble(tok[2], x[1]) || !parseDouble(tok[3], x[2]))
        fail(path, "vertex " + std::to_string(nv + 1) + " (line " + std::to_string(lines.lineNumber()) +
                       "): cannot parse 3 coordinates");
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) fail(path, nonFinite(nv + 1));
      ++nv;
    } else if (s == "f") {
      const long long corners = static_cast<long long>(tok.size()) - 1;
      if (corners < 3) fail(path, tooFewCorners(nf, corners));
      for (std::size_t c = 1; c < tok.size(); ++c) {
        const std::string idx = tok[c].substr(0, tok[c].find('/'));
        long long v;
        if (!parseInt(idx, v))
          fail(path, "face " + std::to_string(nf) + " (line " + std::to_string(lines.lineNumber()) +
                         "): cannot parse vertex index " + quote(tok[c]));
        if (v == 0)
          fail(path, "face " + std::to_string(nf) + " refers to vertex 0 (OBJ vertex numbers start at 1)");
        if (v < 0 && nv + v < 0)
          fail(path, "face " + std::to_string(nf) + " refers to vertex " + std::to_string(v) + " but only " +
                         std::to_string(nv) + " vertices precede it");
        if (v > max_index) {
          max_index = v;
          max_face = nf;
        }
      }
      ++nf;
    } else if (s[0] != '#' && !kObjIgnored.count(s)) {
      fail(path, "not an OBJ file or unsupported OBJ statement: line " + std::to_string(lines.lineNumber()) +
                     " starts with " + quote(s));
    }
  }
  if (max_index > nv) fail(path, outOfRange(max_face, max_index, nv));
  if (nf == 0) fail(path, kNoFaces);
}

// ---------------------------------------------------------------- PLY ----

struct PlyProperty {
  std::string name;
  bool list = false;
  std::string count_type;  // for lists
  std::string type;        // scalar type, or list item type
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

int plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

/// Reads binary PLY values with bounds checks.
class BinaryReader {
 public:
  BinaryReader(const std::string& data, std::size_t pos, bool big_endian)
      : data_(data), pos_(pos), big_(big_endian) {}
  std::size_t remaining() const { return data_.size() - pos_; }
  bool read(const std::string& type, double& out) {
    const int size = plyTypeSize(type);
    if (size == 0 || remaining() < static_cast<std::size_t>(size)) return false;
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, size);
    pos_ += size;
    if (big_ != hostBig()) std::reverse(b, b + size);
    if (type == "char" || type == "int8") out = static_cast<std::int8_t>(b[0]);
    else if (type == "uchar" || type == "uint8") out = b[0];
    else if (type == "short" || type == "int16") out = get<std::int16_t>(b);
    else if (type == "ushort" || type == "uint16") out = get<std::uint16_t>(b);
    else if (type == "int" || type == "int32") out = get<std::int32_t>(b);
    else if (type == "uint" || type == "uint32") out = get<std::uint32_t>(b);
    else if (type == "float" || type == "float32") out = get<float>(b);
    else out = get<double>(b);
    return true;
  }
  bool skip(std::size_t bytes) {
    if (remaining() < bytes) return false;
    pos_ += bytes;
    return true;
  }

 private:
  template <class T>
  static double get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return static_cast<double>(v);
  }
  static bool hostBig() {
    const std::uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 0;
  }
  const std::string& data_;
  std::size_t pos_;
  bool big_;
};

void checkPLY(const std::string& path, const std::string& data) {
  // Header: text lines up to end_header.
  std::size_t pos = 0;
  auto nextHeaderLine = [&](std::string& line) {
    if (pos >= data.size()) return false;
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    line = data.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    return true;
  };
  std::string line;
  if (!nextHeaderLine(line) || line != "ply") fail(path, "not a PLY file: the first line is not 'ply'");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (nextHeaderLine(line)) {
    const auto tok = splitTokens(line);
    if (tok.empty()) continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(path, "PLY header: incomplete format line");
      format = tok[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path, "PLY header: unknown format " + quote(format));
    } else if (tok[0] == "element") {
      PlyElement e;
      if (tok.size() < 3 || !parseInt(tok[2], e.count) || e.count < 0)
        fail(path, "PLY header: invalid element line " + quote(line));
      e.name = tok[1];
      elements.push_back(e);
    } else if (tok[0] == "property") {
      if (elements.empty()) fail(path, "PLY header: property before any element");
      PlyProperty p;
      if (tok.size() >= 5 && tok[1] == "list") {
        p.list = true;
        p.count_type = tok[2];
        p.type = tok[3];
        p.name = tok[4];
        if (plyTypeSize(p.count_type) == 0 || plyTypeSize(p.type) == 0)
          fail(path, "PLY header: unknown property type in " + quote(line));
      } else if (tok.size() >= 3 && tok[1] != "list") {
        p.type = tok[1];
        p.name = tok[2];
        if (plyTypeSize(p.type) == 0) fail(path, "PLY header: unknown property type in " + quote(line));
      } else {
        fail(path, "PLY header: invalid property line " + quote(line));
      }
      elements.back().props.push_back(p);
    } else {
      fail(path, "PLY header: unexpected line " + quote(line));
    }
  }
  if (!ended) fail(path, "PLY header has no 'end_header' line");
  if (format.empty()) fail(path, "PLY header has no 'format' line");

  long long nv = 0;
  for (const auto& e : elements)
    if (e.name == "vertex") nv = e.count;
  bool has_faces = false;
  for (const auto& e : elements) {
    if (e.name == "vertex") {
      int found = 0;
      for (const auto& p : e.props)
        if (!p.list && (p.name == "x" || p.name == "y" || p.name == "z")) ++found;
      if (found != 3) fail(path, "PLY vertex element lacks the x, y, z properties");
    }
    if (e.name == "face" && e.count > 0)
      for (const auto& p : e.props)
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) has_faces = true;
  }
  if (!has_faces) fail(path, kNoFaces);

  const bool ascii = format == "ascii";
  std::vector<std::string> tokens;
  std::size_t ti = 0;
  if (ascii) tokens = splitTokens(data.substr(std::min(pos, data.size())));
  BinaryReader bin(data, std::min(pos, data.size()), format == "binary_big_endian");
  auto readValue = [&](const std::string& type, double& v, bool& parsed) {
    parsed = true;
    if (!ascii) return bin.read(type, v);
    if (ti >= tokens.size()) return false;
    parsed = parseDouble(tokens[ti++], v);
    return true;
  };
  for (const auto& e : elements) {
    if (e.props.empty()) continue;
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    for (long long i = 0; i < e.count; ++i) {
      auto truncated = [&]() {
        fail(path, "file ends inside element '" + e.name + "' " + std::to_string(i) + " of " +
                       std::to_string(e.count));
      };
      for (const auto& p : e.props) {
        double v = 0;
        bool parsed = true;
        if (!p.list) {
          if (!readValue(p.type, v, parsed)) truncated();
          if (!parsed)
            fail(path, "cannot parse property '" + p.name + "' of element '" + e.name + "' " + std::to_string(i) +
                           ": " + quote(tokens[ti - 1]));
          if (is_vertex && (p.name == "x" || p.name == "y" || p.name == "z") && !std::isfinite(v))
            fail(path, nonFinite(i));
          continue;
        }
        if (!readValue(p.count_type, v, parsed)) truncated();
        if (!parsed || v < 0 || v != std::floor(v))
          fail(path, "invalid list length in element '" + e.name + "' " + std::to_string(i));
        const bool indices = is_face && (p.name == "vertex_indices" || p.name == "vertex_index");
        const long long n = static_cast<long long>(v);
        const std::size_t avail = ascii ? tokens.size() - ti : bin.remaining() / plyTypeSize(p.type);
        if (static_cast<unsigned long long>(n) > avail) truncated();
        if (indices && n < 3) fail(path, tooFewCorners(i, n));
        for (long long c = 0; c < n; ++c) {
          if (!indices && !ascii) {
            bin.skip(static_cast<std::size_t>(plyTypeSize(p.type)) * static_cast<std::size_t>(n));
            break;
          }
          if (!readValue(p.type, v, parsed)) truncated();
          if (!indices) continue;
          if (!parsed || v != std::floor(v))
            fail(path, "cannot parse vertex index of face " + std::to_string(i));
          if (v < 0 || v >= static_cast<double>(nv)) fail(path, outOfRange(i, static_cast<long long>(v), nv));
        }
      }
    }
  }
}

// ---------------------------------------------------------------- STL ----

void checkSTL(const std::string& path, const std::string& data) {
  std::uint32_t n32 = 0;
  if (data.size() >= 84) std::memcpy(&n32, data.data() + 80, 4);  // little-endian hosts only (x86/arm)
  const unsigned long long binary_size = 84ull + 50ull * n32;
  std::size_t first = 0;
  while (first < data.size() && std::isspace(static_cast<unsigned char>(data[first]))) ++first;
  const bool solid = data.compare(first, 5, "solid") == 0 &&
                     (first + 5 >= data.size() || std::isspace(static_cast<unsigned char>(data[first + 5])));
  const bool binary = data.size() >= 84 && (binary_size == data.size() || (!solid && binary_size <= data.size()));
  if (binary) {
    if (n32 == 0) fail(path, kNoFaces);
    for (std::uint32_t f = 0; f < n32; ++f) {
      float xyz[9];
      std::memcpy(xyz, data.data() + 84 + 50ull * f + 12, sizeof(xyz));
      for (int k = 0; k < 9; ++k)
        if (!std::isfinite(xyz[k])) fail(path, nonFinite(3ll * f + k / 3));
    }
    return;
  }
  if (!solid)
    fail(path, "not an STL file: it does not start with 'solid' and its size (" + std::to_string(data.size()) +
                   " bytes) does not fit a binary STL");
  const auto tok = splitTokens(data);
  long long facets = 0, vertices = 0, corners = 0;
  bool in_facet = false;
  for (std::size_t i = 0; i < tok.size(); ++i) {
    if (tok[i] == "facet") {
      in_facet = true;
      corners = 0;
    } else if (tok[i] == "vertex") {
      double x[3];
      if (i + 3 >= tok.size() || !parseDouble(tok[i + 1], x[0]) || !parseDouble(tok[i + 2], x[1]) ||
          !parseDouble(tok[i + 3], x[2]))
        fail(path, "vertex " + std::to_string(vertices) + ": cannot parse 3 coordinates");
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) fail(path, nonFinite(vertices));
      ++vertices;
      ++corners;
      i += 3;
    } else if (tok[i] == "endfacet") {
      if (!in_facet) fail(path, "ASCII STL: 'endfacet' without 'facet'");
      if (corners < 3) fail(path, tooFewCorners(facets, corners));
      if (corners > 3)
        fail(path, "face " + std::to_string(facets) + " has " + std::to_string(corners) +
                       " corners (STL facets must be triangles)");
      in_facet = false;
      ++facets;
    }
  }
  if (facets == 0) fail(path, kNoFaces);
}

// ------------------------------------------------------------- welding ----

struct Key3 {
  std::int64_t a, b, c;
  bool operator==(const Key3& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct Key3Hash {
  std::size_t operator()(const Key3& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.a) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.b) + 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.c) + 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

std::int64_t bitsOf(double x) {
  if (x == 0) x = 0;  // +0 and -0 are the same point
  std::int64_t b;
  std::memcpy(&b, &x, sizeof(b));
  return b;
}

/// rep[i] = the earlier referenced vertex i is merged into (or i itself).
std::vector<int> weldRepresentatives(const std::vector<Vec3>& pts, const std::vector<char>& used, double tol) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> rep(n);
  for (int i = 0; i < n; ++i) rep[i] = i;
  if (tol <= 0) {
    std::unordered_map<Key3, int, Key3Hash> seen;
    seen.reserve(pts.size());
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const Key3 k{bitsOf(pts[i].x()), bitsOf(pts[i].y()), bitsOf(pts[i].z())};
      auto it = seen.emplace(k, i).first;
      rep[i] = it->second;
    }
    return rep;
  }
  std::unordered_map<Key3, std::vector<int>, Key3Hash> grid;
  grid.reserve(pts.size());
  const double limit = 4e18;
  auto cell = [&](double x) {
    const double c = std::floor(x / tol);
    return static_cast<std::int64_t>(std::max(-limit, std::min(limit, c)));
  };
  for (int i = 0; i < n; ++i) {
    if (!used[i]) continue;
    const Vec3& p = pts[i];
    const Key3 k{cell(p.x()), cell(p.y()), cell(p.z())};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find(Key3{k.a + dx, k.b + dy, k.c + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((pts[j] - p).norm() <= tol) {
              found = j;
              break;
            }
        }
    if (found >= 0) {
      rep[i] = found;
    } else {
      grid[k].push_back(i);
    }
  }
  return rep;
}

/// Welds (optionally) and drops unreferenced vertices; returns old→new map.
std::vector<int> compact(TriangleSoup& soup, bool weld, double tol, int* welded) {
  const int n = static_cast<int>(soup.points.size());
  std::vector<char> used(n, 0);
  for (std::size_t f = 0; f < soup.triangles.size(); ++f)
    for (int v : soup.triangles[f]) {
      if (v < 0 || v >= n)
        throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " but there are " +
                         std::to_string(n) + " vertices");
      used[v] = 1;
    }
  std::vector<int> rep;
  if (weld) {
    rep = weldRepresentatives(soup.points, used, tol);
  } else {
    rep.resize(n);
    for (int i = 0; i < n; ++i) rep[i] = i;
  }
  std::vector<int> map(n, -1);
  std::vector<Vec3> points;
  int merged = 0;
  for (int i = 0; i < n; ++i) {
    if (!used[i]) continue;
    const int r = rep[i];
    if (r != i) {
      map[i] = map[r];
      ++merged;
    } else {
      map[i] = static_cast<int>(points.size());
      points.push_back(soup.points[i]);
    }
  }
  for (Tri& t : soup.triangles)
    for (int& v : t) v = map[v];
  soup.points = std::move(points);
  if (welded) *welded = merged;
  return map;
}

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "file does not exist");
  if (fs::is_directory(path, ec)) fail(path, "is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open the file for reading (") + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path, "error while reading the file");
  return ss.str();
}

}  // namespace

LoadedMesh loadMesh(const std::string& path, const LoadOptions& options) {
  const std::string ext = lowerExtension(path);
  if (ext.empty()) fail(path, std::string("the file name has no extension (supported: ") + kSupported + ")");
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    fail(path, "unsupported file extension '." + ext + "' (supported: " + kSupported + ")");
  if (!(options.weld_tolerance >= 0) || !std::isfinite(options.weld_tolerance))
    throw InputError("weld tolerance must be a finite number >= 0");

  const std::string data = readWholeFile(path);
  if (data.empty()) fail(path, "the file is empty (0 bytes)");
  {
    std::size_t i = 0;
    while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
    if (i == data.size()) fail(path, "the file is empty (only whitespace)");
  }
  if (ext == "off") checkOFF(path, data);
  else if (ext == "obj") checkOBJ(path, data);
  else if (ext == "ply") checkPLY(path, data);
  else checkSTL(path, data);

  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons);
  } catch (const std::exception& e) {
    fail(path, std::string("the CGAL reader failed: ") + e.what());
  }
  if (!ok) fail(path, "could not be parsed as " + ext + " (CGAL reader failed)");
  if (polygons.empty()) fail(path, kNoFaces);

  LoadedMesh out;
  out.format = ext;
  const long long nv = static_cast<long long>(points.size());
  TriangleSoup& soup = out.soup;
  soup.points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 p(points[i].x(), points[i].y(), points[i].z());
    if (!p.allFinite()) fail(path, nonFinite(static_cast<long long>(i)));
    soup.points.push_back(p);
  }
  if (nv > std::numeric_limits<int>::max() / 4) fail(path, "too many vertices");
  soup.triangles.reserve(polygons.size());
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& poly = polygons[f];
    if (poly.size() < 3) fail(path, tooFewCorners(static_cast<long long>(f), static_cast<long long>(poly.size())));
    for (std::size_t v : poly)
      if (v >= static_cast<std::size_t>(nv)) fail(path, outOfRange(static_cast<long long>(f), static_cast<long long>(v), nv));
    if (poly.size() > 3) ++out.polygons_triangulated;
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      soup.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
  }
  out.input_polygons = static_cast<int>(polygons.size());

  const std::vector<int> map = compact(soup, options.weld, options.weld_tolerance, &out.welded_vertices);
  if (ext == "stl") {
    // CGAL's STL reader already merges identical corners; the file itself has
    // 3 vertex records per facet, numbered 3·facet + corner here.
    out.input_vertices = 3 * out.input_polygons;
    out.vertex_map.resize(out.input_vertices);
    int merged = 0;
    std::vector<char> seen(soup.points.size(), 0);
    for (std::size_t f = 0; f < polygons.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = map[polygons[f][k]];
        out.vertex_map[3 * f + k] = v;
        if (seen[v]) ++merged;
        seen[v] = 1;
      }
    out.welded_vertices = merged;
  } else {
    out.input_vertices = static_cast<int>(nv);
    out.vertex_map = map;
  }
  for (int i = 0; i < static_cast<int>(out.vertex_map.size()); ++i)
    if (out.vertex_map[i] != i) out.indices_changed = true;
  if (static_cast<int>(soup.points.size()) != out.input_vertices) out.indices_changed = true;
  return out;
}

std::vector<int> weldVertices(TriangleSoup& soup, double tolerance) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance)) throw InputError("weld tolerance must be a finite number >= 0");
  return compact(soup, true, tolerance, nullptr);
}

void saveMesh(const std::string& path, const TriangleSoup& soup) {
  const std::string ext = lowerExtension(path);
  if (ext != "off" && ext != "ply")
    fail(path, "cannot save with extension '." + ext + "' (supported for writing: .off, .ply)");
  const long long nv = static_cast<long long>(soup.points.size());
  for (std::size_t f = 0; f < soup.triangles.size(); ++f)
    for (int v : soup.triangles[f])
      if (v < 0 || v >= nv) fail(path, "cannot save: " + outOfRange(static_cast<long long>(f), v, nv));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, std::string("cannot open the file for writing (") + std::strerror(errno) + ")");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  if (ext == "off") {
    out << "OFF\n" << soup.points.size() << ' ' << soup.triangles.size() << " 0\n";
  } else {
    out << "ply\nformat ascii 1.0\ncomment written by ropecage\n"
        << "element vertex " << soup.points.size() << "\nproperty double x\nproperty double y\nproperty double z\n"
        << "element face " << soup.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  }
  for (const Vec3& p : soup.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Tri& t : soup.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  out.flush();
  if (!out) fail(path, "error while writing the file");
}

}  // namespace ropecage::core
