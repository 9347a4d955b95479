// ropecage/core/io.cpp — mesh loading: dedicated OFF and PLY readers, CGAL's
// polygon-soup readers for OBJ and STL.
//
// CGAL's readers are not safe on every bad input (checked by experiment with
// CGAL 5.5): the OFF reader resizes its arrays to the header counts and each
// polygon to its corner count (a corrupt count allocates gigabytes), the PLY
// reader does the same with list counts, the OBJ reader accepts index 0 and
// one-past-the-end indices, the STL reader returns "success" with 0 faces on
// text that is not STL, and every reader fails without saying why on "nan" or
// "inf" text. So each OBJ/STL file is first scanned by a small format checker
// here, which never allocates from a count read in the file and reports the
// first problem with its position; only then does CGAL read it, and the
// result is checked again (finite coordinates, indices in range, ≥ 3
// corners). OFF and PLY files are read by the checker itself (parseOFF,
// parsePLY): one pass without copies, 4-5× faster than CGAL's readers on
// large files, with the same messages.
#include "ropecage/core/io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
std::string quote(const std::string& s) { return "'" + printable(s, 24) + "'"; }

bool parseDouble(const std::string& tok, double& x) {
  if (tok.empty()) return false;
  const char* b = tok.c_str();
  char* e = nullptr;
  x = std::strtod(b, &e);  // overflow gives ±inf, caught as non-finite by the caller
  return e == b + tok.size();  // the whole token: a NUL inside ends strtod, not the token
}

bool parseInt(const std::string& tok, long long& v) {
  if (tok.empty()) return false;
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  v = std::strtoll(b, &e, 10);
  return e == b + tok.size() && errno != ERANGE;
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
std::string outOfRange(long long face, const std::string& vertex, long long nv) {
  return "face " + std::to_string(face) + " refers to vertex " + vertex + " but the file has " + std::to_string(nv) +
         " vertices";
}
std::string outOfRange(long long face, long long vertex, long long nv) {
  return outOfRange(face, std::to_string(vertex), nv);
}
/// A whole-number index read as a double (PLY): as an integer when it is
/// one a long long holds, else as %g (casting it would be undefined).
std::string indexText(double v) {
  if (std::abs(v) < 9.2e18) return std::to_string(static_cast<long long>(v));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
std::string tooFewCorners(long long face, long long corners) {
  return "face " + std::to_string(face) + " has " + std::to_string(corners) +
         " corners (a polygon needs at least 3)";
}
const char* const kNoFaces = "the file has no faces";

// ------------------------------------------------------- fast tokens ----

/// A token of the text (no copy).
struct Tok {
  const char* b = nullptr;
  const char* e = nullptr;
  std::string str() const { return std::string(b, e); }
  bool operator==(const char* s) const {
    const std::size_t n = std::strlen(s);
    return static_cast<std::size_t>(e - b) == n && std::memcmp(b, s, n) == 0;
  }
};

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// The lines of a text as tokens without copying: '#' comments stripped
/// (optionally), blank lines skipped — the same lines and tokens as
/// LineReader, an order of magnitude faster.
class FastLines {
 public:
  FastLines(const char* begin, const char* end, bool strip_comments = true)
      : p_(begin), end_(end), strip_(strip_comments) {}
  bool next(std::vector<Tok>& tokens) {
    while (p_ < end_) {
      ++line_no_;
      tokens.clear();
      const char* q = p_;
      bool comment = false;
      while (q < end_ && *q != '\n') {
        if (strip_ && *q == '#') comment = true;
        if (comment || isBlank(*q)) {
          ++q;
          continue;
        }
        Tok t;
        t.b = q;
        while (q < end_ && *q != '\n' && !isBlank(*q) && !(strip_ && *q == '#')) ++q;
        t.e = q;
        tokens.push_back(t);
      }
      p_ = q < end_ ? q + 1 : end_;
      if (!tokens.empty()) return true;
    }
    return false;
  }
  int lineNumber() const { return line_no_; }
  const char* position() const { return p_; }

 private:
  const char* p_;
  const char* end_;
  bool strip_;
  int line_no_ = 0;
};

/// strtod semantics on a token (the whole token must be a number; overflow
/// gives ±inf), with std::from_chars for the common case.
bool parseDouble(const Tok& t, double& x) {
  if (t.b == t.e) return false;
  const char* b = t.b;
  if (*b == '+' && t.e - b > 1 && *(b + 1) != '-' && *(b + 1) != '+') ++b;
  const auto r = std::from_chars(b, t.e, x);
  if (r.ec == std::errc() && r.ptr == t.e) return true;
  // Hex floats, out-of-range values and the like: exactly what strtod does.
  return parseDouble(t.str(), x);
}

/// strtoll(…, 10) semantics on a token: the whole token, no overflow.
bool parseInt(const Tok& t, long long& v) {
  const char* b = t.b;
  if (b == t.e) return false;
  bool neg = false;
  if (*b == '+' || *b == '-') {
    neg = *b == '-';
    ++b;
  }
  if (b == t.e) return false;
  unsigned long long acc = 0;
  for (const char* q = b; q < t.e; ++q) {
    if (*q < '0' || *q > '9') return false;
    acc = acc * 10 + static_cast<unsigned>(*q - '0');
    if (acc > 9223372036854775808ull) return false;  // out of range
  }
  if (!neg && acc > 9223372036854775807ull) return false;
  v = neg ? static_cast<long long>(0 - acc) : static_cast<long long>(acc);
  return true;
}

std::string quoteTok(const Tok& t) { return quote(t.str()); }

/// Polygons as loaded: polygon p has indices index[start[p] .. start[p+1]).
struct Polygons {
  std::vector<std::size_t> start{0};
  std::vector<std::size_t> index;
  std::size_t size() const { return start.size() - 1; }
};

// ---------------------------------------------------------------- OFF ----

/// Reads an ASCII OFF file, checking every value on the way (never
/// allocating from a count read in the file before the data is there), and
/// reports the first problem with its position.
void parseOFF(const std::string& path, const std::string& text, std::vector<Vec3>& points, Polygons& polys) {
  FastLines lines(text.data(), text.data() + text.size());
  std::vector<Tok> tok;
  if (!lines.next(tok)) fail(path, "not an OFF file: no header (only blanks or comments)");
  std::size_t k = 0;
  const std::string kw = tok[0].str();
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
  } else if (!parseInt(tok[0], dummy)) {
    fail(path, "not an OFF file: expected an 'OFF' header, found " + quote(kw));
  }
  std::vector<Tok> counts(tok.begin() + static_cast<std::ptrdiff_t>(k), tok.end());
  if (counts.empty()) {
    if (!lines.next(tok)) fail(path, "OFF header has no vertex/face counts");
    counts = tok;
  }
  long long nv = -1, nf = -1;
  if (counts.size() < 2 || !parseInt(counts[0], nv) || !parseInt(counts[1], nf) || nv < 0 || nf < 0)
    fail(path, "invalid OFF header: expected vertex, face and edge counts, found " + quoteTok(counts[0]));
  // Reserve only what the file can hold (at least 6 bytes per vertex line, 8 per face line).
  points.reserve(static_cast<std::size_t>(std::min<long long>(nv, static_cast<long long>(text.size() / 6))));
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next(tok))
      fail(path, "file ends after " + std::to_string(i) + " of the " + std::to_string(nv) +
                     " vertices declared in the header");
    double x[3];
    if (tok.size() < 3 || !parseDouble(tok[0], x[0]) || !parseDouble(tok[1], x[1]) || !parseDouble(tok[2], x[2]))
      fail(path, "vertex " + std::to_string(i) + " (line " + std::to_string(lines.lineNumber()) +
                     "): cannot parse 3 coordinates from " +
                     quote(tok[0].str() + (tok.size() > 1 ? " " + tok[1].str() : "")));
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) fail(path, nonFinite(i));
    points.emplace_back(x[0], x[1], x[2]);
  }
  if (nf == 0) fail(path, kNoFaces);
  const std::size_t room = text.size() / 8;
  polys.start.reserve(static_cast<std::size_t>(std::min<long long>(nf, static_cast<long long>(room))) + 1);
  polys.index.reserve(3 * static_cast<std::size_t>(std::min<long long>(nf, static_cast<long long>(room))));
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(tok))
      fail(path, "file ends after " + std::to_string(f) + " of the " + std::to_string(nf) +
                     " faces declared in the header");
    long long n;
    if (!parseInt(tok[0], n))
      fail(path, "face " + std::to_string(f) + " (line " + std::to_string(lines.lineNumber()) +
                     "): cannot parse the corner count " + quoteTok(tok[0]));
    if (n < 3) fail(path, tooFewCorners(f, n));
    if (static_cast<long long>(tok.size()) - 1 < n)
      fail(path, "face " + std::to_string(f) + " (line " + std::to_string(lines.lineNumber()) + "): expected " +
                     std::to_string(n) + " vertex indices, found " + std::to_string(tok.size() - 1));
    for (long long c = 1; c <= n; ++c) {
      long long v;
      if (!parseInt(tok[c], v))
        fail(path, "face " + std::to_string(f) + " (line " + std::to_string(lines.lineNumber()) +
                       "): cannot parse vertex index " + quoteTok(tok[c]));
      if (v < 0 || v >= nv) fail(path, outOfRange(f, v, nv));
      polys.index.push_back(static_cast<std::size_t>(v));
    }
    polys.start.push_back(polys.index.size());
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
  int type_code = 0, count_code = 0;  // resolved plyTypeCode of type / count_type
  int role = -1;                      // 0, 1, 2: x, y, z of a vertex; 3: face indices; -1 other
};

/// Type names to codes 1..8 (char, uchar, short, ushort, int, uint, float, double); 0 unknown.
int plyTypeCode(const std::string& t) {
  if (t == "char" || t == "int8") return 1;
  if (t == "uchar" || t == "uint8") return 2;
  if (t == "short" || t == "int16") return 3;
  if (t == "ushort" || t == "uint16") return 4;
  if (t == "int" || t == "int32") return 5;
  if (t == "uint" || t == "uint32") return 6;
  if (t == "float" || t == "float32") return 7;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
constexpr int kPlySize[9] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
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
  bool read(int code, double& out) {
    const int size = kPlySize[code];
    if (size == 0 || remaining() < static_cast<std::size_t>(size)) return false;
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, size);
    pos_ += size;
    if (big_ != host_big_) std::reverse(b, b + size);
    switch (code) {
      case 1: out = static_cast<std::int8_t>(b[0]); break;
      case 2: out = b[0]; break;
      case 3: out = get<std::int16_t>(b); break;
      case 4: out = get<std::uint16_t>(b); break;
      case 5: out = get<std::int32_t>(b); break;
      case 6: out = get<std::uint32_t>(b); break;
      case 7: out = get<float>(b); break;
      default: out = get<double>(b); break;
    }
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
  bool host_big_ = hostBig();
};

/// Reads a PLY file (ASCII or binary), checking every value on the way;
/// collects the vertex element's x, y, z and the face element's
/// vertex_indices (or vertex_index) lists.
void parsePLY(const std::string& path, const std::string& data, std::vector<Vec3>& points, Polygons& polys) {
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

  for (auto& e : elements)
    for (auto& p : e.props) {
      p.type_code = plyTypeCode(p.type);
      p.count_code = p.list ? plyTypeCode(p.count_type) : 0;
      if (e.name == "vertex" && !p.list && (p.name == "x" || p.name == "y" || p.name == "z")) p.role = p.name[0] - 'x';
      if (e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) p.role = 3;
    }
  const bool ascii = format == "ascii";
  // ASCII body: whitespace-separated tokens, read one at a time.
  const char* cur = data.data() + std::min(pos, data.size());
  const char* const end = data.data() + data.size();
  Tok last;
  auto nextToken = [&](Tok& t) {
    while (cur < end && std::isspace(static_cast<unsigned char>(*cur))) ++cur;
    if (cur >= end) return false;
    t.b = cur;
    while (cur < end && !std::isspace(static_cast<unsigned char>(*cur))) ++cur;
    t.e = cur;
    return true;
  };
  BinaryReader bin(data, std::min(pos, data.size()), format == "binary_big_endian");
  auto readValue = [&](int code, double& v, bool& parsed) {
    parsed = true;
    if (!ascii) return bin.read(code, v);
    if (!nextToken(last)) return false;
    parsed = parseDouble(last, v);
    return true;
  };
  bool vertices_read = false, faces_read = false;
  for (const auto& e : elements) {
    if (e.props.empty()) continue;
    const bool is_vertex = e.name == "vertex" && !vertices_read;
    const bool is_face = e.name == "face" && !faces_read;
    vertices_read = vertices_read || is_vertex;
    faces_read = faces_read || is_face;
    if (is_vertex)
      points.reserve(static_cast<std::size_t>(std::min<long long>(e.count, static_cast<long long>(data.size() / 3))));
    for (long long i = 0; i < e.count; ++i) {
      Vec3 xyz = Vec3::Zero();
      auto truncated = [&]() {
        fail(path, "file ends inside element '" + e.name + "' " + std::to_string(i) + " of " +
                       std::to_string(e.count));
      };
      for (const auto& p : e.props) {
        double v = 0;
        bool parsed = true;
        if (!p.list) {
          if (!readValue(p.type_code, v, parsed)) truncated();
          if (!parsed)
            fail(path, "cannot parse property '" + p.name + "' of element '" + e.name + "' " + std::to_string(i) +
                           ": " + quoteTok(last));
          if (is_vertex && p.role >= 0) {
            if (!std::isfinite(v)) fail(path, nonFinite(i));
            xyz[p.role] = v;
          }
          continue;
        }
        if (!readValue(p.count_code, v, parsed)) truncated();
        if (!parsed || !(v >= 0) || v != std::floor(v))
          fail(path, "invalid list length in element '" + e.name + "' " + std::to_string(i));
        const bool indices = is_face && p.role == 3;
        // Values left: at most one per two bytes in ASCII (a digit and a separator).
        const std::size_t avail =
            ascii ? static_cast<std::size_t>(end - cur) / 2 + 1 : bin.remaining() / kPlySize[p.type_code];
        // Compared as doubles first: an ASCII or float length can be 1e30,
        // which no integer type holds.
        if (v > static_cast<double>(avail)) truncated();
        const long long n = static_cast<long long>(v);
        if (indices && n < 3) fail(path, tooFewCorners(i, n));
        for (long long c = 0; c < n; ++c) {
          if (!indices && !ascii) {
            bin.skip(static_cast<std::size_t>(kPlySize[p.type_code]) * static_cast<std::size_t>(n));
            break;
          }
          if (!readValue(p.type_code, v, parsed)) truncated();
          if (!indices) continue;
          if (!parsed || v != std::floor(v))
            fail(path, "cannot parse vertex index of face " + std::to_string(i));
          if (v < 0 || v >= static_cast<double>(nv)) fail(path, outOfRange(i, indexText(v), nv));
          polys.index.push_back(static_cast<std::size_t>(v));
        }
        if (indices) polys.start.push_back(polys.index.size());
      }
      if (is_vertex) points.push_back(xyz);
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
    // Open addressing on the coordinate bits: the first vertex at a position
    // represents it (an unordered_map took a third of the loading time).
    std::size_t cap = 16;
    while (cap < 2 * static_cast<std::size_t>(n)) cap *= 2;
    std::vector<int> slot(cap, -1);
    const Key3Hash hash;
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const Key3 k{bitsOf(pts[i].x()), bitsOf(pts[i].y()), bitsOf(pts[i].z())};
      // Coordinates read as floats have all-zero low mantissa bits: finish
      // the hash with a full avalanche (splitmix64) before taking low bits.
      std::uint64_t z = static_cast<std::uint64_t>(hash(k)) + 0x9E3779B97F4A7C15ull;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      std::size_t j = static_cast<std::size_t>(z) & (cap - 1);
      for (;;) {
        const int o = slot[j];
        if (o < 0) {
          slot[j] = i;
          break;
        }
        if (Key3{bitsOf(pts[o].x()), bitsOf(pts[o].y()), bitsOf(pts[o].z())} == k) {
          rep[i] = o;
          break;
        }
        j = (j + 1) & (cap - 1);
      }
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
  std::string data;
  const auto size = fs::file_size(path, ec);
  if (!ec) {
    data.resize(static_cast<std::size_t>(size));
    in.read(data.data(), static_cast<std::streamsize>(size));
    data.resize(static_cast<std::size_t>(in.gcount()));
  }
  // Anything beyond the size (a file still growing, or a size unknown): read on.
  std::ostringstream rest;
  rest << in.rdbuf();
  data += rest.str();
  if (in.bad()) fail(path, "error while reading the file");
  return data;
}

}  // namespace

std::string printable(const std::string& token, std::size_t max_bytes) {
  std::string out = token.substr(0, max_bytes);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) >= 127) c = '?';
  return token.size() > max_bytes ? out + "..." : out;
}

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
  // OFF and PLY: one dedicated pass that checks and reads (CGAL's readers
  // took 4× longer on a 742k-face OFF, and trusted its counts); OBJ and STL:
  // the checker, then CGAL's polygon-soup reader.
  std::vector<Vec3> pts;
  Polygons polys;
  if (ext == "off" || ext == "ply") {
    if (ext == "off")
      parseOFF(path, data, pts, polys);
    else
      parsePLY(path, data, pts, polys);
  } else {
    if (ext == "obj")
      checkOBJ(path, data);
    else
      checkSTL(path, data);
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    bool ok = false;
    try {
      ok = CGAL::IO::read_polygon_soup(path, points, polygons);
    } catch (const std::exception& e) {
      fail(path, std::string("the CGAL reader failed: ") + e.what());
    }
    if (!ok) fail(path, "could not be parsed as " + ext + " (CGAL reader failed)");
    pts.reserve(points.size());
    for (const Point& q : points) pts.emplace_back(q.x(), q.y(), q.z());
    for (const auto& poly : polygons) {
      polys.index.insert(polys.index.end(), poly.begin(), poly.end());
      polys.start.push_back(polys.index.size());
    }
  }
  if (polys.size() == 0) fail(path, kNoFaces);

  LoadedMesh out;
  out.format = ext;
  const long long nv = static_cast<long long>(pts.size());
  TriangleSoup& soup = out.soup;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].allFinite()) fail(path, nonFinite(static_cast<long long>(i)));
  soup.points = std::move(pts);
  if (nv > std::numeric_limits<int>::max() / 4) fail(path, "too many vertices");
  // Every polygon has 3 corners or more before the size is taken (a reader
  // that returned fewer made the count below wrap round: fuzz finding 9).
  for (std::size_t f = 0; f < polys.size(); ++f)
    if (polys.start[f + 1] - polys.start[f] < 3)
      fail(path, tooFewCorners(static_cast<long long>(f), static_cast<long long>(polys.start[f + 1] - polys.start[f])));
  soup.triangles.reserve(polys.index.size() - 2 * polys.size());
  for (std::size_t f = 0; f < polys.size(); ++f) {
    const std::size_t* poly = polys.index.data() + polys.start[f];
    const std::size_t n = polys.start[f + 1] - polys.start[f];
    for (std::size_t k = 0; k < n; ++k)
      if (poly[k] >= static_cast<std::size_t>(nv))
        fail(path, outOfRange(static_cast<long long>(f), static_cast<long long>(poly[k]), nv));
    if (n > 3) ++out.polygons_triangulated;
    for (std::size_t k = 1; k + 1 < n; ++k)
      soup.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
  }
  out.input_polygons = static_cast<int>(polys.size());

  const std::vector<int> map = compact(soup, options.weld, options.weld_tolerance, &out.welded_vertices);
  if (ext == "stl") {
    // CGAL's STL reader already merges identical corners; the file itself has
    // 3 vertex records per facet, numbered 3·facet + corner here.
    out.input_vertices = 3 * out.input_polygons;
    out.vertex_map.resize(out.input_vertices);
    int merged = 0;
    std::vector<char> seen(soup.points.size(), 0);
    for (std::size_t f = 0; f < polys.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = map[polys.index[polys.start[f] + k]];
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
