#include "geometry/obj_import.h"

// tinyobjloader's implementation is compiled here from Debian's header, not linked from its
// shared library: the sanitizer and fuzz builds then instrument the parser too.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <stdexcept>
#include <streambuf>

namespace grasp::geometry {
namespace {

/// An istream's buffer over text that stays alive: tinyobjloader reads streams, and a copy
/// of the file would cost as much as the parse.
struct TextBuffer : std::streambuf {
  explicit TextBuffer(std::string_view text) {
    char* begin = const_cast<char*>(text.data());  // read only: the get area is never written
    setg(begin, begin, begin + text.size());
  }
};

/// Twice the signed area's normal of the polygon (Newell's method), m².
Eigen::Vector3d PolygonNormal(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) n += p[k].cross(p[(k + 1) % p.size()]);
  return n;
}

/// The vertex positions of the OBJ text, as doubles correctly rounded from their decimal
/// text (std::from_chars). tinyobjloader's parser is not used for them: it rounds to float
/// (its default `real_t`; a 17-digit coordinate came back with a relative error up to 6e-8)
/// and its own decimal parse is not correctly rounded either, and it reads a coordinate it
/// cannot parse ("nan", "abc") or one that is missing as 0 without a word. Lines are split
/// and `v` lines found as tinyobjloader does (at CR or LF; spaces and tabs), so the vertices
/// are the ones its faces index; `expected` is its count.
/// @throws std::invalid_argument naming `name` and the vertex for a coordinate that is
///   missing, not a number (the whole field: "1.5abc" is not read as 1.5) or not finite.
std::vector<Eigen::Vector3d> ReadVertexPositions(std::string_view text, std::size_t expected, double scale_to_m,
                                                 const std::string& name) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(expected);
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  for (std::size_t at = 0; at < text.size() && points.size() < expected;) {
    const std::size_t end = std::min(text.size(), text.find_first_of("\r\n", at));  // as tinyobjloader splits lines
    const std::string_view line = text.substr(at, end - at);
    at = end + 1;
    std::size_t i = 0;
    while (i < line.size() && blank(line[i])) ++i;
    if (i + 1 >= line.size() || line[i] != 'v' || !blank(line[i + 1])) continue;
    i += 2;
    const std::size_t vertex = points.size();
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) {
      while (i < line.size() && blank(line[i])) ++i;
      std::size_t j = i;
      while (j < line.size() && !blank(line[j])) ++j;
      const std::string_view token = line.substr(i, j - i);
      i = j;
      if (token.empty()) {
        throw std::invalid_argument(name + ": vertex " + std::to_string(vertex) + " has " + std::to_string(k) +
                                    " coordinates, not 3");
      }
      const char* first = token.data() + (token.front() == '+' ? 1 : 0);
      const char* last = token.data() + token.size();
      double value = 0;
      auto [stop, error] = std::from_chars(first, last, value);
      if (error == std::errc::result_out_of_range && stop == last) {  // an underflow is 0 or subnormal
        value = std::strtod(std::string(token).c_str(), nullptr);
        error = std::errc();
      }
      if (error != std::errc() || stop != last) {
        throw std::invalid_argument(name + ": vertex " + std::to_string(vertex) + " has a coordinate that is not a " +
                                    "number ('" + std::string(token) + "')");
      }
      if (!std::isfinite(value)) {
        throw std::invalid_argument(name + ": vertex " + std::to_string(vertex) + " has a non-finite coordinate ('" +
                                    std::string(token) + "')");
      }
      p[k] = scale_to_m * value;
    }
    points.push_back(p);
  }
  if (points.size() != expected) {  // (a line split tinyobjloader's way cannot give fewer)
    throw std::invalid_argument(name + ": cannot import: " + std::to_string(points.size()) + " vertex lines read, " +
                                "tinyobjloader counted " + std::to_string(expected));
  }
  return points;
}

}  // namespace

bool IsObjFormat(const std::string& format_or_extension) {
  std::string f = format_or_extension;
  if (!f.empty() && f.front() == '.') f.erase(0, 1);
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return f == "obj";
}

TriangleSoup ImportObjSoup(std::string_view text, const std::string& name, double scale_to_m) {
  TextBuffer buffer(text);
  std::istream in(&buffer);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  // No material reader: mtllib lines are skipped. No triangulation: tinyobjloader's reads
  // vertex positions by unchecked indices; the fan below checks them first.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, /*triangulate=*/false)) {
    throw std::invalid_argument(name + ": cannot import: " + (err.empty() ? "malformed OBJ" : err));
  }
  TriangleSoup soup;
  soup.points = ReadVertexPositions(text, attrib.vertices.size() / 3, scale_to_m, name);
  const int num_points = static_cast<int>(soup.points.size());
  int nonconvex = 0, first_nonconvex = -1;
  std::vector<Eigen::Vector3d> corners;
  for (const tinyobj::shape_t& shape : shapes) {
    soup.points_and_lines += static_cast<int>(shape.lines.num_line_vertices.size() + shape.points.indices.size());
    const tinyobj::mesh_t& mesh = shape.mesh;
    if (mesh.num_face_vertices.empty()) continue;
    ++soup.meshes;
    std::size_t at = 0;
    for (const unsigned char count : mesh.num_face_vertices) {
      const int n = count;
      const std::size_t first = at;
      at += static_cast<std::size_t>(n);
      if (at > mesh.indices.size()) break;  // (tinyobjloader gives an index per face corner)
      auto index = [&](int k) { return mesh.indices[first + static_cast<std::size_t>(k)].vertex_index; };
      if (n < 3) {
        ++soup.points_and_lines;
        continue;
      }
      const auto face = static_cast<int>(soup.faces.size());
      // An index out of range is left for MakeMesh(), which names the face; the fan only
      // looks at positions when every index is valid.
      bool valid = true;
      for (int k = 0; k < n; ++k) valid = valid && index(k) >= 0 && index(k) < num_points;
      int start = 0;
      if (valid && n > 3) {
        corners.clear();
        for (int k = 0; k < n; ++k) corners.push_back(soup.points[static_cast<std::size_t>(index(k))]);
        const Eigen::Vector3d normal = PolygonNormal(corners);
        std::vector<int> reflex;
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d& a = corners[(k + n - 1) % n];
          const Eigen::Vector3d& b = corners[k];
          const Eigen::Vector3d& c = corners[(k + 1) % n];
          if ((b - a).cross(c - b).dot(normal) < 0) reflex.push_back(k);
        }
        if (n == 4 && reflex.size() == 1) {
          start = reflex.front();  // the diagonal from the reflex corner splits a concave quad
        } else if (!reflex.empty()) {
          if (nonconvex++ == 0) first_nonconvex = face;
        }
      }
      for (int k = 1; k + 1 < n; ++k) {
        soup.faces.emplace_back(index(start), index((start + k) % n), index((start + k + 1) % n));
      }
    }
  }
  if (nonconvex > 0) {
    soup.warnings.push_back(std::to_string(nonconvex) + " non-convex polygons fan-triangulated (the first is " +
                            "triangle " + std::to_string(first_nonconvex) + "): their triangles may overlap");
  }
  return soup;
}

}  // namespace grasp::geometry
