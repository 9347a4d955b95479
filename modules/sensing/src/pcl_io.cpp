// PCD / PLY point-cloud files (PCL io), with their checks. The only
// translation unit of the module that includes PCL's io.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include <spdlog/spdlog.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "ropecage/core/io.hpp"
#include "ropecage/sensing/pcd.hpp"
#include "ropecage/sensing/ply_cloud.hpp"

namespace ropecage::sensing {

using core::InputError;
namespace fs = std::filesystem;

namespace {

/// Silences PCL's console while a reader runs (its errors become our InputError).
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

bool hasField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(), [&](const pcl::PCLPointField& f) { return f.name == name; });
}

std::string fieldList(const pcl::PCLPointCloud2& blob) {
  std::string s;
  for (const auto& f : blob.fields) s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "none" : s;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
}

bool parseUnsigned(const std::string& t, unsigned long long& v) {
  if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 12) return false;
  v = std::stoull(t);
  return true;
}

// Limits of the pre-check: a count or point size above 2^24 and more than
// 2^32 points are not a depth cloud (and would allocate gigabytes).
constexpr unsigned long long kMaxCount = 1ull << 24;
constexpr unsigned long long kMaxPoints = 1ull << 32;

bool parseNumber(const std::string& t) {
  if (t == "nan" || t == "NaN" || t == "NAN" || t == "-nan") return true;
  const char* begin = t.c_str();
  char* end = nullptr;
  std::strtod(begin, &end);
  return end != begin && end == begin + t.size();  // the whole token: a NUL inside ends strtod, not the token
}

/// Checks a PCD file's header and data size before PCL reads it: PCL
/// crashes on some garbage and reads non-numeric ASCII values as 0.
void checkPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto bad = [&](int line, const std::string& why) {
    throw InputError(path + ": corrupt PCD file (" + (line > 0 ? "line " + std::to_string(line) + ": " : "") + why + ")");
  };
  size_t pos = 0;
  int line_no = 0;
  std::vector<std::string> fields, types;
  std::vector<unsigned long long> sizes, counts;
  unsigned long long width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false, have_size = false, have_type = false, have_count = false;
  std::string data;
  std::map<std::string, int> first_line;  // header key -> the line that gave it
  while (pos < bytes.size() && data.empty()) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    // PCL splits header lines on spaces, tabs and CR and reads the first
    // token as the key: a line of only "\r" or one starting with blanks made
    // PCDReader::read dereference null (found by fuzz_pcd).
    if (!line.empty() && std::isspace(static_cast<unsigned char>(line[0])))
      bad(line_no, "header line starts with a space, tab or CR");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (unsigned char c : line)
      if (c < 32 && c != '\t') bad(line_no, "binary bytes in the header: not a PCD file");
    const auto tok = tokens(line);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string& key = tok[0];
    const std::vector<std::string> args(tok.begin() + 1, tok.end());
    // PCL acts on every header line as it comes: a POINTS line resizes the
    // cloud's data to POINTS × the point's bytes at once, so a header with
    // "POINTS 1999999999" and then "POINTS 4" passed the checks below (they
    // see the last) and made PCL take 24 GB (found by fuzz_pcd). A key given
    // twice is rejected.
    {
      const auto first = first_line.find(key);
      if (first != first_line.end()) bad(line_no, key + " given twice (first on line " + std::to_string(first->second) + ")");
      first_line.emplace(key, line_no);
    }
    auto count_list = [&](std::vector<unsigned long long>& out) {
      out.clear();
      for (const auto& a : args) {
        unsigned long long v = 0;
        if (!parseUnsigned(a, v) || v == 0) bad(line_no, key + " value '" + a.substr(0, 20) + "' is not a positive integer");
        if (v > kMaxCount) bad(line_no, key + " value " + a + " exceeds the limit of " + std::to_string(kMaxCount));
        out.push_back(v);
      }
    };
    auto single = [&](unsigned long long& out) {
      if (args.size() != 1 || !parseUnsigned(args[0], out)) bad(line_no, key + " needs one non-negative integer");
    };
    if (key == "VERSION") {
      static const char* kVersions[] = {"0.5", ".5", "0.6", ".6", "0.7", ".7"};
      if (args.size() != 1 || std::none_of(std::begin(kVersions), std::end(kVersions), [&](const char* v) { return args[0] == v; }))
        bad(line_no, "VERSION '" + (args.empty() ? std::string() : args[0].substr(0, 20)) + "' (expected 0.5, 0.6 or 0.7)");
    } else if (key == "FIELDS") {
      fields = args;
    } else if (key == "SIZE") {
      count_list(sizes);
      have_size = true;
      for (auto v : sizes)
        if (v != 1 && v != 2 && v != 4 && v != 8) bad(line_no, "SIZE " + std::to_string(v) + " (expected 1, 2, 4 or 8)");
    } else if (key == "TYPE") {
      types = args;
      have_type = true;
      for (const auto& t : types)
        if (t != "F" && t != "I" && t != "U") bad(line_no, "TYPE '" + t + "' (expected F, I or U)");
    } else if (key == "COUNT") {
      count_list(counts);
      have_count = true;
    } else if (key == "WIDTH") {
      single(width);
      have_width = true;
    } else if (key == "HEIGHT") {
      single(height);
    } else if (key == "POINTS") {
      single(points);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (args.size() != 7 || !std::all_of(args.begin(), args.end(), parseNumber))
        bad(line_no, "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
    } else if (key == "DATA") {
      if (args.size() != 1 || (args[0] != "ascii" && args[0] != "binary" && args[0] != "binary_compressed"))
        bad(line_no, "DATA must be ascii, binary or binary_compressed");
      data = args[0];
    } else {
      bad(line_no, "unknown header line '" + (line.size() > 40 ? line.substr(0, 40) + "..." : line) + "': not a PCD file");
    }
  }
  if (data.empty()) bad(0, "no DATA line: not a PCD file, or the header is truncated");
  if (fields.empty()) bad(0, "no FIELDS line");
  if (!have_size || !have_type) bad(0, "no SIZE or TYPE line");
  if (!have_count) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    bad(0, "FIELDS, SIZE, TYPE and COUNT list different numbers of fields");
  for (size_t i = 0; i < fields.size(); ++i)
    if (types[i] == "F" && sizes[i] != 4 && sizes[i] != 8) bad(0, "float field '" + fields[i] + "' of SIZE " + std::to_string(sizes[i]));
  if (!have_width || !have_points) bad(0, "no WIDTH or POINTS line");
  // x, y, z as 4- or 8-byte floats, one value each (anything else would turn
  // every point into the origin or garbage).
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find(fields.begin(), fields.end(), axis);
    if (it == fields.end())
      throw InputError(path + ": PCD file has no x, y, z fields (fields: " + [&] {
        std::string l;
        for (const auto& f : fields) l += (l.empty() ? "" : " ") + f.substr(0, 20);
        return l;
      }() + ")");
    const size_t i = static_cast<size_t>(it - fields.begin());
    if (types[i] != "F" || (sizes[i] != 4 && sizes[i] != 8) || counts[i] != 1)
      bad(0, std::string("field '") + axis + "' is TYPE " + types[i] + " SIZE " + std::to_string(sizes[i]) + " COUNT " +
                 std::to_string(counts[i]) + " (expected TYPE F, SIZE 4 or 8, COUNT 1)");
  }
  // Products below: POINTS <= 2^32 and a point's bytes and values <= 2^24,
  // so none overflows 64 bits.
  if (width > kMaxPoints || height > kMaxPoints || points > kMaxPoints)
    bad(0, "WIDTH, HEIGHT or POINTS above the limit of " + std::to_string(kMaxPoints));
  if (static_cast<unsigned __int128>(width) * height != points)
    bad(0, "WIDTH x HEIGHT = " + std::to_string(width) + " x " + std::to_string(height) + " but POINTS = " +
               std::to_string(points));
  unsigned long long values = 0, step = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    values += counts[i];
    step += counts[i] * sizes[i];
  }
  const size_t remaining = pos <= bytes.size() ? bytes.size() - pos : 0;
  if (step > kMaxCount) bad(0, "a point of " + std::to_string(step) + " bytes exceeds the limit of " + std::to_string(kMaxCount));
  // No ASCII value takes less than one byte: a header claiming more is
  // rejected before the values are parsed (binary sizes are checked below).
  if (data == "ascii" && points * values > remaining)
    bad(0, "POINTS " + std::to_string(points) + " need at least " + std::to_string(points * values) +
               " bytes of ascii data, the file holds " + std::to_string(remaining));
  // PCL 1.13's header loop does not stop at DATA: it goes on reading lines,
  // skips empty ones and "#" comments, and takes any line whose first token
  // (after trimming) starts with a header keyword as one more header line,
  // until a line that does not. A binary body beginning "FIELDS" or "COLUMNS"
  // (PCL's old name for FIELDS) made it append a 10^14-byte string and crash
  // (found by fuzz_pcd, fuzz/regress/pcd/found_*_in_body_*). Walk the body the
  // way PCL does and reject what it would read as header. No float data a
  // sensor writes starts with these bytes in practice.
  if (data != "ascii") {
    static const char* kKeywords[] = {"VERSION", "FIELDS", "COLUMNS", "SIZE",   "TYPE", "COUNT",
                                      "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    size_t at = pos;
    while (at < bytes.size()) {
      size_t end = bytes.find('\n', at);
      if (end == std::string::npos) end = bytes.size();
      const size_t line_begin = at;
      at = end + 1;
      if (end == line_begin) continue;  // empty line: PCL skips it
      size_t t = line_begin;            // boost::trim, then the first token
      while (t < end && std::isspace(static_cast<unsigned char>(bytes[t]))) ++t;
      if (t < end && bytes[t] == '#') continue;  // a comment: PCL skips it
      const char* hit = nullptr;
      for (const char* kw : kKeywords)
        if (bytes.compare(t, std::strlen(kw), kw) == 0) hit = kw;
      if (!hit) break;  // PCL stops here and reads the body from the DATA line on
      bad(0, "the " + data + " data " + (line_begin == pos ? "begins" : "has a line beginning") + " with the header keyword " +
                 hit + " (PCL would read it as a header line)");
    }
  }
  if (data == "binary") {
    if (remaining < points * step)
      bad(0, "binary data holds " + std::to_string(remaining) + " bytes, the header needs " + std::to_string(points * step));
  } else if (data == "binary_compressed") {
    if (remaining < 8) bad(0, "binary_compressed data is truncated");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, bytes.data() + pos, 4);
    std::memcpy(&uncompressed, bytes.data() + pos + 4, 4);
    if (compressed > remaining - 8) bad(0, "binary_compressed data is truncated");
    if (uncompressed != points * step)
      bad(0, "binary_compressed data says " + std::to_string(uncompressed) + " bytes uncompressed, the header needs " +
                 std::to_string(points * step));
    if (compressed == 0 && uncompressed != 0) bad(0, "binary_compressed data has a compressed size of 0");
    // An LZF back-reference of 3 bytes gives at most 264: a claim above 256 x
    // the compressed size (+ slack) is corrupt, whatever the data.
    if (uncompressed > 256ull * compressed + 64)
      bad(0, "binary_compressed data claims " + std::to_string(uncompressed) + " bytes from " +
                 std::to_string(compressed) + " compressed (more than LZF can give)");
  } else {
    unsigned long long seen = 0;
    while (pos < bytes.size() && seen < points) {
      size_t end = bytes.find('\n', pos);
      if (end == std::string::npos) end = bytes.size();
      const std::string line = bytes.substr(pos, end - pos);
      pos = end + 1;
      ++line_no;
      const auto tok = tokens(line);
      if (tok.empty()) continue;
      if (tok.size() != values)
        bad(line_no, std::to_string(tok.size()) + " values, the header declares " + std::to_string(values));
      for (const auto& t : tok)
        if (!parseNumber(t)) bad(line_no, "'" + core::printable(t, 20) + "' is not a number");
      ++seen;
    }
    if (seen < points)
      bad(0, "ASCII data holds " + std::to_string(seen) + " points, the header declares " + std::to_string(points));
  }
}

/// What checkPly learnt that the reading needs.
struct PlyLayout {
  /// Points PCL fills with zeros: an obj_info grid larger than the vertex
  /// count with no range_grid to place the vertices (PCL's own writer does
  /// this for a flat cloud whose NaN points it dropped). Points from
  /// `vertices` on are not measurements.
  unsigned long long vertices = 0;
  bool padded = false;
};

/// Checks an ASCII PLY's values (PCL's PLY reader takes non-numbers as 0), a
/// binary PLY's size, and the layouts PCL's reader misreads or asserts on.
PlyLayout checkPly(const std::string& path) {
  PlyLayout layout;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { throw InputError(path + ": corrupt PLY file (" + why + ")"); };
  if (bytes.compare(0, 4, "ply\n") != 0 && bytes.compare(0, 5, "ply\r\n") != 0) bad("does not start with 'ply'");
  // The header ends where PCL's parser ends it: at the first line whose first
  // word is end_header (not at the first "end_header" anywhere: a property
  // named "xend_header" once made this check read PCL's header lines as data).
  size_t header_end = std::string::npos, body = 0;
  for (size_t at = 0; at < bytes.size();) {
    size_t eol = bytes.find('\n', at);
    if (eol == std::string::npos) eol = bytes.size();
    const auto tok = tokens(bytes.substr(at, eol - at));
    if (!tok.empty() && tok[0] == "end_header") {
      header_end = at;
      body = std::min(eol + 1, bytes.size());
      break;
    }
    at = eol + 1;
  }
  if (header_end == std::string::npos) bad("no end_header: not a PLY file, or the header is truncated");
  struct Property {
    bool list = false;
    int size = 0;         // bytes of a scalar (or of the list's items)
    int count_size = 0;   // bytes of a list's length
    bool count_signed = false;
    std::string name, type;  // type: the scalar's (or the list items')
  };
  struct Element {
    std::string name;
    unsigned long long count = 0;
    std::vector<Property> props;
  };
  auto type_size = [&](const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    bad("unknown property type '" + t + "'");
    return 0;
  };
  std::vector<Element> elements;
  std::string format;
  // The cloud's width and height as PCL's reader sets them from the header:
  // obj_info num_cols / num_rows when read, the vertex count at the vertex
  // element unless both are set by then. PCL sizes the cloud from them.
  unsigned long long cols = 0, rows = 0;
  bool obj_grid = false;  // an obj_info num_cols or num_rows was given
  std::istringstream header(bytes.substr(0, header_end));
  std::string line;
  while (std::getline(header, line)) {
    for (unsigned char c : line)
      if (c < 32 && c != '\t' && c != '\r') bad("binary bytes in the header");
    const auto tok = tokens(line);
    if (tok.empty()) continue;
    // PCL finds the keyword after any blank, but hands obj_info lines on
    // whole to a split whose first word must be obj_info (an assertion).
    if (std::isspace(static_cast<unsigned char>(line[0])))
      bad("header line '" + core::printable(line, 40) + "' starts with a space, tab or CR");
    if (tok[0] == "ply" || tok[0] == "comment") continue;
    if (tok[0] == "obj_info") {  // PCL takes the cloud's width and height from these two
      if (tok.size() >= 3 && (tok[1] == "num_cols" || tok[1] == "num_rows")) {
        unsigned long long v = 0;
        if (!parseUnsigned(tok[2], v) || v == 0 || v > 0x7FFFFFFFull)  // PCL reads them with atoi
          bad("obj_info " + tok[1] + " '" + core::printable(tok[2], 20) + "' is not a positive integer below 2^31");
        (tok[1] == "num_cols" ? cols : rows) = v;  // PCL sets the width or height at once
        obj_grid = true;
      }
      continue;
    }
    if (tok[0] == "format") {
      if (tok.size() < 2) bad("format line without a format");
      format = tok[1];
    } else if (tok[0] == "element") {
      unsigned long long n = 0;
      if (tok.size() != 3 || !parseUnsigned(tok[2], n)) bad("bad element line '" + line + "'");
      for (const auto& e : elements)
        if (e.name == tok[1]) bad("element '" + tok[1] + "' given twice");
      if (tok[1] == "vertex" && (cols == 0 || rows == 0)) {  // PCL: the grid unless one side is missing
        cols = n;
        rows = 1;
      }
      elements.push_back({tok[1], n, {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) bad("property before any element");
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.count_size = type_size(tok[2]);
        if (tok[2] == "float" || tok[2] == "float32" || tok[2] == "double" || tok[2] == "float64")
          bad("list length of type '" + tok[2] + "' (an integer type expected)");
        p.count_signed = tok[2] == "char" || tok[2] == "int8" || tok[2] == "short" || tok[2] == "int16" ||
                         tok[2] == "int" || tok[2] == "int32";
        p.list = true;
        p.size = type_size(tok[3]);
        p.type = tok[3];
      } else if (tok.size() == 3) {
        p.size = type_size(tok[1]);
        p.type = tok[1];
      } else {
        bad("bad property line '" + line + "'");
      }
      p.name = tok.back();
      Element& e = elements.back();
      for (const auto& q : e.props)
        if (q.name == p.name) bad("property '" + p.name + "' given twice in element '" + e.name + "'");
      if (p.list && e.name == "vertex")
        bad("list property '" + p.name + "' in element 'vertex' (a cloud's vertices have scalar properties only)");
      e.props.push_back(p);
    } else {
      bad("unknown header line '" + (line.size() > 40 ? line.substr(0, 40) + "..." : line) + "'");
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    bad("format must be ascii, binary_little_endian or binary_big_endian");
  // What PCL's PLY reader asserts on (Debian builds it with assertions on,
  // so a user's file aborts the process) or sizes the cloud from.
  for (const auto& e : elements) {
    // Records of nothing: PCL (and the walks below) would loop over them.
    if (e.props.empty() && e.count > 0)
      bad("element '" + e.name + "' has " + std::to_string(e.count) + " records but no property");
    if (e.name != "vertex") continue;
    // uchar colour: PCL packs red, green and blue into one field made at
    // red and filled at blue; in any other layout it writes the coordinates
    // where its own field table does not have them (uchar blue after x y z
    // alone: x comes back as the colour's bits; red before x y z: (7, 8, 9)
    // as (8, 9, 0)), or, with no coordinates to overwrite, asserts.
    auto channel = [](const Property& p) {
      if (p.type != "uchar" && p.type != "uint8") return -1;
      if (p.name == "red" || p.name == "diffuse_red") return 0;
      if (p.name == "green" || p.name == "diffuse_green") return 1;
      if (p.name == "blue" || p.name == "diffuse_blue") return 2;
      return -1;
    };
    for (int i = 0; i < static_cast<int>(e.props.size()); ++i) {
      const int c = channel(e.props[i]);
      if (c < 0) continue;
      if (c != 0 || i + 2 >= static_cast<int>(e.props.size()) || channel(e.props[i + 1]) != 1 ||
          channel(e.props[i + 2]) != 2)
        bad("uchar colour in element 'vertex' must be red, green and blue, side by side in that order");
      i += 2;
    }
    // PCL allocates cols × rows points and writes the vertices into the
    // first ones: more vertices than that is an assertion; fewer is PCL's
    // own writer with NaN points dropped, placed by a range_grid of cols ×
    // rows records (bounded by the file) or, for a flat cloud, not placed
    // (the rest are zeros: `padded`, capped at 10^8 points).
    const unsigned long long grid =
        cols > std::numeric_limits<unsigned long long>::max() / rows ? std::numeric_limits<unsigned long long>::max()
                                                                     : cols * rows;  // rows ≥ 1 here
    const auto where = [&] {
      return std::string(obj_grid ? "obj_info num_cols × num_rows = " : "the vertex count makes the cloud ") +
             std::to_string(cols) + " × " + std::to_string(rows);
    };
    if (e.count > grid) bad(where() + " but element 'vertex' has " + std::to_string(e.count));
    const auto range = std::find_if(elements.begin(), elements.end(), [](const Element& x) { return x.name == "range_grid"; });
    if (range != elements.end()) {
      if (range->count != grid)
        bad(where() + " but element 'range_grid' has " + std::to_string(range->count) + " records");
    } else if (e.count < grid) {
      if (rows > 1 || grid > 100000000ull)
        bad(where() + " but element 'vertex' has " + std::to_string(e.count) + " and no range_grid places them");
      layout.vertices = e.count;
      layout.padded = true;
    }
  }
  if (format == "ascii") {
    std::istringstream data(bytes.substr(body));
    std::string t;
    auto next = [&](const std::string& element) {
      if (!(data >> t)) bad("data ends inside element '" + element + "'");
      if (!parseNumber(t)) bad("'" + core::printable(t, 20) + "' in element '" + element + "' is not a number");
      return std::strtod(t.c_str(), nullptr);
    };
    for (const auto& e : elements)
      for (unsigned long long i = 0; i < e.count; ++i)
        for (const auto& p : e.props) {
          if (!p.list) {
            next(e.name);
            continue;
          }
          const double n = next(e.name);
          if (!(n >= 0 && n < 1e6 && n == std::floor(n))) bad("bad list length in element '" + e.name + "'");
          for (int k = 0; k < static_cast<int>(n); ++k) next(e.name);
        }
    return layout;
  }
  // Binary: walk the elements in order. PCL sizes the cloud from the vertex
  // count before it reads a byte, so a count the data cannot hold must be
  // caught here even when a later element (faces) has lists: a 200-byte file
  // claiming 2·10⁹ vertices took PCL 23 GB. A fixed-size element is one
  // multiplication; an element with lists is walked record by record (each
  // at least one byte, so the walk is bounded by the file).
  const bool big = format == "binary_big_endian";
  const unsigned long long size = bytes.size();
  unsigned long long pos = body;
  auto ends = [&](const Element& e, unsigned long long i) {
    bad("binary data ends inside element '" + e.name + "', record " + std::to_string(i) + " of " +
        std::to_string(e.count));
  };
  auto length_at = [&](unsigned long long at, const Property& p) -> long long {
    unsigned long long v = 0;
    for (int k = 0; k < p.count_size; ++k) {
      const unsigned long long b = static_cast<unsigned char>(bytes[at + (big ? k : p.count_size - 1 - k)]);
      v = (v << 8) | b;
    }
    if (p.count_signed && p.count_size < 8 && (v >> (8 * p.count_size - 1)) != 0) return -1;  // negative
    return static_cast<long long>(v);
  };
  for (const auto& e : elements) {
    if (e.props.empty()) continue;  // no records (checked above)
    const bool lists = std::any_of(e.props.begin(), e.props.end(), [](const Property& p) { return p.list; });
    if (!lists) {
      unsigned long long step = 0;
      for (const auto& p : e.props) step += p.size;
      if (e.count > (size - pos) / step)  // no overflow: step ≥ 1
        bad("binary data ends inside element '" + e.name + "' (" + std::to_string(e.count) + " records of " +
            std::to_string(step) + " bytes; " + std::to_string(size - pos) + " bytes of data left)");
      pos += step * e.count;
      continue;
    }
    for (unsigned long long i = 0; i < e.count; ++i)
      for (const auto& p : e.props) {
        if (!p.list) {
          if (size - pos < static_cast<unsigned long long>(p.size)) ends(e, i);
          pos += p.size;
          continue;
        }
        if (size - pos < static_cast<unsigned long long>(p.count_size)) ends(e, i);
        const long long n = length_at(pos, p);
        if (n < 0) bad("negative list length in element '" + e.name + "' " + std::to_string(i));
        pos += p.count_size;
        if (static_cast<unsigned long long>(n) > (size - pos) / p.size) ends(e, i);
        pos += static_cast<unsigned long long>(n) * p.size;
      }
  }
  return layout;
}

}  // namespace

namespace {

View readCloudFile(const std::string& path, const std::string& expected) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  if (fs::file_size(path, ec) == 0) throw InputError(path + ": empty file");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != expected)
    throw InputError(path + ": expected a " + expected + " file");

  const std::string kind = ext == ".pcd" ? "PCD" : "PLY";

  PlyLayout ply;
  if (ext == ".pcd") checkPcd(path);
  else ply = checkPly(path);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int rc = -1;
  try {
    QuietPcl quiet;
    int version = 0;
    if (ext == ".pcd") {
      pcl::PCDReader reader;
      rc = reader.read(path, blob, origin, orientation, version);
    } else {
      pcl::PLYReader reader;
      rc = reader.read(path, blob, origin, orientation, version);
    }
  } catch (const std::exception& e) {
    throw InputError(path + ": corrupt " + kind + " file (" + e.what() + ")");
  }
  if (rc < 0) throw InputError(path + ": corrupt " + kind + " file (PCL could not parse its header or data)");
  if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
    throw InputError(path + ": " + kind + " file has no x, y, z fields (fields: " + fieldList(blob) + ")");
  const size_t n = static_cast<size_t>(blob.width) * blob.height;
  if (n == 0) throw InputError(path + ": " + kind + " file has no points");
  if (blob.data.size() < n * blob.point_step || blob.row_step < blob.width * blob.point_step)
    throw InputError(path + ": corrupt " + kind + " file (header says " + std::to_string(n) +
                     " points, data holds fewer)");

  // Read x, y, z (any numeric type; PCL's fromPCLPointCloud2 only matches
  // float fields) and the packed colour (rgb / rgba, its 4 raw bytes).
  auto field = [&](const std::string& name) -> const pcl::PCLPointField* {
    for (const auto& f : blob.fields)
      if (f.name == name) return &f;
    return nullptr;
  };
  const pcl::PCLPointField* fx = field("x");
  const pcl::PCLPointField* fy = field("y");
  const pcl::PCLPointField* fz = field("z");
  const pcl::PCLPointField* frgb = field("rgb") ? field("rgb") : field("rgba");
  auto width_of = [](std::uint8_t t) {
    switch (t) {
      case pcl::PCLPointField::INT8: case pcl::PCLPointField::UINT8: return 1;
      case pcl::PCLPointField::INT16: case pcl::PCLPointField::UINT16: return 2;
      case pcl::PCLPointField::INT32: case pcl::PCLPointField::UINT32: case pcl::PCLPointField::FLOAT32: return 4;
      case pcl::PCLPointField::FLOAT64: return 8;
      default: return 0;
    }
  };
  for (const auto* f : {fx, fy, fz, frgb})
    if (f && (width_of(f->datatype) == 0 || f->offset + width_of(f->datatype) > blob.point_step))
      throw InputError(path + ": corrupt " + kind + " file (field '" + f->name + "' has an unusable type or offset)");
  if (frgb && width_of(frgb->datatype) != 4)
    throw InputError(path + ": " + kind + " field '" + frgb->name + "' is not 4 bytes (packed 0x00RRGGBB expected)");
  auto value = [](const std::uint8_t* p, std::uint8_t t) -> float {
    auto get = [p](auto v) {
      std::memcpy(&v, p, sizeof v);
      return v;
    };
    switch (t) {
      case pcl::PCLPointField::INT8: return static_cast<float>(get(std::int8_t{}));
      case pcl::PCLPointField::UINT8: return static_cast<float>(get(std::uint8_t{}));
      case pcl::PCLPointField::INT16: return static_cast<float>(get(std::int16_t{}));
      case pcl::PCLPointField::UINT16: return static_cast<float>(get(std::uint16_t{}));
      case pcl::PCLPointField::INT32: return static_cast<float>(get(std::int32_t{}));
      case pcl::PCLPointField::UINT32: return static_cast<float>(get(std::uint32_t{}));
      case pcl::PCLPointField::FLOAT32: return get(float{});
      default: return static_cast<float>(get(double{}));
    }
  };
  View c;
  c.name = path;
  c.points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = blob.data.data() + (i / blob.width) * blob.row_step + (i % blob.width) * blob.point_step;
    c.points.emplace_back(value(p + fx->offset, fx->datatype), value(p + fy->offset, fy->datatype),
                          value(p + fz->offset, fz->datatype));
    if (frgb) {
      std::uint32_t rgb = 0;
      std::memcpy(&rgb, p + frgb->offset, 4);
      c.rgb.push_back(rgb & 0x00FFFFFFu);
    }
  }
  // PCL's zeros where its writer dropped NaN points (checkPly): not measurements.
  if (ply.padded)
    for (size_t i = ply.vertices; i < n; ++i) c.points[i] = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  size_t finite = 0;
  for (size_t i = 0; i < n; ++i) {
    if (c.points[i].array().isInf().any())
      throw InputError(path + ": point " + std::to_string(i) + " has an infinite coordinate");
    finite += c.points[i].allFinite();
  }
  if (finite == 0) throw InputError(path + ": every point is NaN (no measurement)");
  c.width = static_cast<int>(blob.width);
  c.height = static_cast<int>(blob.height);

  // Sensor pose: PCD VIEWPOINT (PLY: identity).
  const Vec3 position = origin.head<3>().cast<double>();
  Eigen::Quaterniond q = orientation.cast<double>();
  if (!(position.allFinite() && q.coeffs().allFinite() && q.norm() > 1e-6))
    throw InputError(path + ": VIEWPOINT is not a translation and a quaternion (tx ty tz qw qx qy qz)");
  // VIEWPOINT is text with a few digits: always normalise; warn when it is
  // more than rounding away from a unit quaternion.
  if (std::abs(q.norm() - 1.0) > 1e-4) spdlog::warn("{}: VIEWPOINT quaternion has norm {:.6g}; normalised", path, q.norm());
  q.normalize();
  c.sensor_pose.linear() = q.toRotationMatrix();
  c.sensor_pose.translation() = position;
  return c;
}

}  // namespace

View readPcd(const std::string& path) { return readCloudFile(path, ".pcd"); }
View readPlyCloud(const std::string& path) { return readCloudFile(path, ".ply"); }

void writePcd(const std::string& path, const View& view) {

  view.validate(path);
  const Vec3 t = view.sensor_pose.translation();
  const Eigen::Vector4f origin(static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z()), 0.0f);
  const Eigen::Quaternionf orientation = Eigen::Quaterniond(view.sensor_pose.rotation()).cast<float>();
  int rc = 0;
  auto fill = [&](auto& pts) {
    pts.width = static_cast<std::uint32_t>(view.width);
    pts.height = static_cast<std::uint32_t>(view.height);
    pts.is_dense = view.finitePoints() == view.size();
    pts.sensor_origin_ = origin;
    pts.sensor_orientation_ = orientation;
  };
  QuietPcl quiet;
  if (!view.rgb.empty()) {
    pcl::PointCloud<pcl::PointXYZRGB> pts;
    pts.resize(view.points.size());
    for (size_t i = 0; i < view.points.size(); ++i) {
      pts[i].x = static_cast<float>(view.points[i].x());
      pts[i].y = static_cast<float>(view.points[i].y());
      pts[i].z = static_cast<float>(view.points[i].z());
      pts[i].rgba = view.rgb[i] | 0xFF000000u;
    }
    fill(pts);
    rc = pcl::io::savePCDFileBinary(path, pts);
  } else {
    pcl::PointCloud<pcl::PointXYZ> pts;
    pts.resize(view.points.size());
    for (size_t i = 0; i < view.points.size(); ++i) {
      pts[i].x = static_cast<float>(view.points[i].x());
      pts[i].y = static_cast<float>(view.points[i].y());
      pts[i].z = static_cast<float>(view.points[i].z());
    }
    fill(pts);
    rc = pcl::io::savePCDFileBinary(path, pts);
  }
  if (rc < 0) throw InputError(path + ": cannot write the PCD file");
}

}  // namespace ropecage::sensing
