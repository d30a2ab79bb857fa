#include "apps/mesh_report_io.h"

#include <iomanip>
#include <sstream>

namespace grasp::io {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json Mat(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(Vec(m.row(i).transpose()));
  return rows;
}

std::string Fmt(const Eigen::Vector3d& v, int precision = 6) {
  std::ostringstream out;
  out << std::setprecision(precision) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

}  // namespace

json MeshReportToJson(const std::string& file, double scale_to_m, const geometry::MeshLoadReport& load,
                      const geometry::MeshReport& r) {
  json j;
  j["file"] = file;
  j["units_scale"] = scale_to_m;
  j["triangles"] = r.triangles;
  j["vertices"] = r.vertices;
  j["components"] = r.components;
  j["source_meshes"] = load.meshes;
  j["defects"] = {{"boundary_edges", r.boundary_edges},
                  {"non_manifold_edges", r.non_manifold_edges},
                  {"degenerate_faces_dropped", load.degenerate_faces},
                  {"duplicate_vertices_joined", load.duplicate_vertices},
                  {"points_and_lines_dropped", load.points_and_lines}};
  j["watertight"] = r.watertight;
  j["orientable"] = r.orientable;
  j["winding"] = {{"faces_flipped", r.faces_flipped}, {"components_turned_outward", r.components_turned_outward}};
  j["bounds"] = {{"min", Vec(r.bounds.min())}, {"max", Vec(r.bounds.max())}};
  j["surface_area"] = r.surface_area;
  if (r.mass) {
    j["mass_properties"] = {{"volume", r.mass->volume},
                            {"centroid", Vec(r.mass->centroid)},
                            {"inertia_per_density", Mat(r.mass->inertia_per_density)}};
  } else {
    j["mass_properties"] = nullptr;
  }
  j["centroid"] = Vec(r.centroid);
  j["centroid_is_volumetric"] = r.centroid_is_volumetric;
  json warnings = load.warnings;
  for (const auto& w : r.warnings) warnings.push_back(w);
  j["warnings"] = warnings;
  return j;
}

std::string FormatMeshReport(const std::string& file, double scale_to_m, const geometry::MeshLoadReport& load,
                             const geometry::MeshReport& r) {
  std::ostringstream out;
  out << std::setprecision(6);
  out << "mesh: " << file << " (scale to metres " << scale_to_m << ", " << load.meshes << " source mesh"
      << (load.meshes == 1 ? "" : "es") << ")\n";
  out << "  triangles " << r.triangles << ", vertices " << r.vertices << ", components " << r.components << "\n";
  out << "  boundary edges " << r.boundary_edges << ", non-manifold edges " << r.non_manifold_edges
      << ", degenerate faces dropped " << load.degenerate_faces << ", duplicate vertices joined "
      << load.duplicate_vertices << "\n";
  out << "  watertight: " << (r.watertight ? "yes" : "no") << ", orientable: " << (r.orientable ? "yes" : "no")
      << ", faces flipped for consistency " << r.faces_flipped << ", components turned outward "
      << r.components_turned_outward << "\n";
  out << "  bounds: " << Fmt(r.bounds.min()) << " to " << Fmt(r.bounds.max()) << " m (size "
      << Fmt(r.bounds.sizes()) << ")\n";
  out << "  surface area: " << r.surface_area << " m^2\n";
  if (r.mass) {
    out << "  volume: " << r.mass->volume << " m^3\n";
    out << "  centroid (volume): " << Fmt(r.mass->centroid) << " m\n";
    const Eigen::Matrix3d& I = r.mass->inertia_per_density;
    out << "  inertia about the centroid per unit density (m^5): diag " << Fmt(I.diagonal())
        << ", off-diagonal [" << I(0, 1) << ", " << I(0, 2) << ", " << I(1, 2) << "]\n";
  } else {
    out << "  volume: undefined (the mesh is not watertight)\n";
    out << "  centroid (area-weighted surface): " << Fmt(r.centroid) << " m\n";
  }
  return out.str();
}

}  // namespace grasp::io
