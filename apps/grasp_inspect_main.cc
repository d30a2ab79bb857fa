// grasp-inspect MESH [--units m|cm|mm|in | --scale S] [--json] [--curvature-at POINTS.csv]:
// load a mesh and print its validation report, or the surface geometry at given points.
// Exit codes: 0 inspected (warnings on stderr), 2 bad input, 1 internal error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/command_line.h"
#include "apps/isolated_import.h"
#include "apps/mesh_report_io.h"
#include "geometry/surface_point_geometry.h"
#include "planner/hand_model.h"

namespace {

/// Rows "x,y,z" (m); blank lines and an optional header line "x,y,z" are skipped.
std::vector<Eigen::Vector3d> ReadPoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open for reading");
  std::vector<Eigen::Vector3d> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (number == 1 && line.find_first_of("xX") != std::string::npos) continue;  // header
    std::istringstream row(line);
    Eigen::Vector3d p;
    char c1 = 0, c2 = 0;
    std::string rest;
    if (!(row >> p.x() >> c1 >> p.y() >> c2 >> p.z()) || c1 != ',' || c2 != ',' || (row >> rest) || !p.allFinite()) {
      throw std::invalid_argument(path + ":" + std::to_string(number) + ": expected three finite numbers x,y,z, got '" +
                                  line + "'");
    }
    points.push_back(p);
  }
  return points;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Load a mesh with assimp and report its size, defects, orientation and mass properties."};
  std::string path, units;
  double scale = 0.0;
  bool as_json = false;
  app.add_option("MESH", path, "mesh file (any format assimp imports)")->required();
  auto* units_option = app.add_option("--units", units, "length unit of the file: m, cm, mm or in (default m)");
  app.add_option("--scale", scale, "metres per file unit, instead of --units")
      ->check(grasp::io::Positive("m per unit"))
      ->excludes(units_option);
  app.add_flag("--json", as_json, "write the report as JSON to stdout");
  std::string points_path;
  double tip_radius = 0.01;
  auto* points_option = app.add_option(
      "--curvature-at", points_path,
      "CSV of points x,y,z (m, after --units): write x,y,z,nx,ny,nz,k1,k2,d1x,d1y,d1z,near_crease "
      "for the nearest surface point of each, in order, to stdout");
  points_option->excludes("--json");
  app.add_option("--fingertip-radius", tip_radius,
                 "fingertip radius (m) for near_crease, which looks as far as the planner does: half of it "
                 "(default 0.01)")
      ->check(grasp::io::Positive("m"));
  if (const std::optional<int> code = grasp::io::ParseCommandLine(app, argc, argv, "grasp-inspect")) return *code;
  return grasp::io::RunTool("grasp-inspect", [&]() -> int {
    grasp::geometry::MeshLoadOptions options;
    if (!units.empty()) options.scale_to_m = grasp::geometry::MetresPer(grasp::geometry::ParseLengthUnit(units));
    if (scale > 0.0) options.scale_to_m = scale;
    grasp::geometry::LoadedMesh loaded = grasp::io::LoadMeshIsolated(path, options);  // a crash in assimp is bad input
    const grasp::geometry::MeshReport report = grasp::geometry::OrientAndValidate(&loaded.mesh);
    if (!points_path.empty()) {
      const std::vector<Eigen::Vector3d> points = ReadPoints(points_path);
      const grasp::geometry::SurfaceQuery query(loaded.mesh);
      const grasp::geometry::CurvatureEstimator curvature(loaded.mesh);
      grasp::planner::HandModel hand;  // the planner's crease rule for this tip
      hand.tip_radius = tip_radius;
      std::string out = "x,y,z,nx,ny,nz,k1,k2,d1x,d1y,d1z,near_crease\n";
      char row[512];
      for (const Eigen::Vector3d& p : points) {
        const auto g = grasp::geometry::DescribeSurfaceAt(query, curvature, p, hand.crease_reach());
        const auto& c = g.curvature;
        const Eigen::Vector3d& q = g.projection.p_OS;
        std::snprintf(row, sizeof row, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", q.x(), q.y(),
                      q.z(), c.nhat.x(), c.nhat.y(), c.nhat.z(), c.kappa1, c.kappa2, c.d1.x(), c.d1.y(), c.d1.z(),
                      g.near_crease ? 1 : 0);
        out += row;
      }
      std::cout << out;
    } else if (as_json) {
      std::cout << grasp::io::MeshReportToJson(path, options.scale_to_m, loaded.report, report).dump(2) << "\n";
    } else {
      std::cout << grasp::io::FormatMeshReport(path, options.scale_to_m, loaded.report, report);
    }
    for (const auto& w : loaded.report.warnings) std::cerr << "grasp-inspect: warning: " << w << "\n";
    for (const auto& w : report.warnings) std::cerr << "grasp-inspect: warning: " << w << "\n";
    return 0;
  });
}
