#pragma once
/// @file
/// Wavefront OBJ import with tinyobjloader (Debian's libtinyobjloader-dev), in this process:
/// the format nearly every scanned-object dataset (YCB, Google Scanned Objects) ships. It
/// reads a 16k-triangle YCB scan in about 4 ms; assimp's first import in a process took
/// 56 ms here (its importer registry and two 16 MiB buffers; 78–104 ms in a fresh child,
/// as the tools ran it), later ones about 5 ms. tinyobjloader gives the faces; the vertex
/// coordinates are parsed here, as doubles correctly rounded from the file's decimals
/// (std::from_chars, equal to strtod), so a mesh written with 17 digits reads back bit for
/// bit and plans as its arrays do. assimp (and tinyobjloader's own parse) read floats: other
/// formats' coordinates stay float-rounded. Unlike assimp's importers it is fuzzed
/// in-process (tests/fuzz/fuzz_mesh_import.cc), so the tools need no child process for OBJ
/// files.

#include <string>
#include <string_view>

#include "geometry/mesh_loader.h"

namespace grasp::geometry {

/// The triangles of the OBJ text `text` (its vertices times `scale_to_m`, in face order;
/// one "mesh" per OBJ object or group that has faces). Polygons are fan-triangulated, a
/// quad from its reflex corner if it has one (as assimp does); a polygon that is not convex
/// is reported in the soup's `warnings`. Materials (`mtllib`) are not read.
/// @throws std::invalid_argument naming `name` when tinyobjloader rejects the text, or
///   naming the vertex for a coordinate that is missing or not a finite number.
TriangleSoup ImportObjSoup(std::string_view text, const std::string& name, double scale_to_m);

/// Whether a format hint or file extension ("obj", ".OBJ") is read by ImportObjSoup().
bool IsObjFormat(const std::string& format_or_extension);

}  // namespace grasp::geometry
