// hand-recheck MESH HAND.json PLAN.json [--first N]: re-checks a hand plan from outside, the
// measurement of issue 32's table (BENCHMARKS.md, "Real hands"): the test's own URDF walk at
// each reported grasp's joint_positions and hand_pose, every link's collision surface sampled
// 0.5 mm apart, the exact signed distance of each sample to the object mesh
// (tests/planner/hand_recheck.h), and each contact's distance to its finger's collision
// surface. The first N grasps of each list (default 5). One line per grasp, then a summary:
//   grasps, fingertip bodies > 1 mm inside within 30 mm of their own contact, other links
//   > 1 mm inside, contacts > 1 mm off their finger's surface, the deepest point (mm).
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/file_io.h"
#include "apps/plan_json.h"
#include "geometry/mesh_loader.h"
#include "tests/planner/hand_recheck.h"

namespace gp = grasp::planner;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 6) {
    std::cerr << "usage: hand-recheck MESH HAND.json PLAN.json [--first N]\n";
    return 2;
  }
  try {
    const int first = argc == 6 ? std::stoi(argv[5]) : 5;
    const grasp::geometry::TriangleMesh mesh = grasp::geometry::LoadMesh(argv[1]).mesh;
    const gp::HandModel hand = grasp::io::ParseHandJson(grasp::io::ReadTextFile(argv[2]), argv[2]);
    if (!hand.articulated) throw std::invalid_argument(std::string(argv[2]) + ": not a URDF hand");
    const gp::ArticulatedHand& a = *hand.articulated;
    const gp::test::UrdfWalk walk(a.urdf_path);
    const gp::test::SampledHand samples(a, 0.0005);
    const gp::test::SignedDistance object(mesh);
    const nlohmann::json plan = nlohmann::json::parse(grasp::io::ReadTextFile(argv[3]));
    int grasps = 0, tip_inside = 0, link_inside = 0, contacts = 0, off = 0;
    double deepest = 0, worst_off = 0;
    for (const char* list : {"grasps", "frictional_grasps"}) {
      if (!plan.contains(list)) continue;
      int taken = 0;
      for (const nlohmann::json& g : plan[list]) {
        if (taken++ >= first) break;
        gp::test::PlannedHandGrasp grasp;
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) grasp.X_OP.linear()(r, c) = g["hand_pose"]["rotation"][3 * r + c].get<double>();
          grasp.X_OP.translation()[r] = g["hand_pose"]["translation"][r].get<double>();
        }
        for (const auto& item : g["joint_positions"].items()) grasp.q[item.key()] = item.value().get<double>();
        for (std::size_t i = 0; i < g["contacts"].size(); ++i) {
          const auto& p = g["contacts"][i]["position"];
          grasp.p_OC.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
          grasp.finger_links.push_back(g["finger_links"][i].get<std::string>());
        }
        const gp::test::HandClearance check = gp::test::RecheckHandGrasp(a, walk, samples, object, grasp);
        ++grasps;
        bool tip = false, link = false;
        std::ostringstream line;
        line << list << " rank " << g["rank"] << ":";
        for (const auto& d : check.links) {
          if (d.depth <= 1e-3) continue;
          const bool near_own = d.carries_contact && d.from_contact <= 0.03;
          (near_own ? tip : link) = true;
          line << " " << d.link << " " << d.depth * 1e3 << " mm inside, " << d.from_contact * 1e3
               << " mm from " << (d.carries_contact ? "its contact;" : "a contact;");
        }
        for (std::size_t i = 0; i < check.contact_off_surface.size(); ++i) {
          ++contacts;
          worst_off = std::max(worst_off, check.contact_off_surface[i]);
          if (check.contact_off_surface[i] > 1e-3) {
            ++off;
            line << " contact " << i << " " << check.contact_off_surface[i] * 1e3 << " mm off its finger;";
          }
        }
        deepest = std::max(deepest, check.deepest());
        tip_inside += tip;
        link_inside += link;
        std::cout << line.str() << "\n";
      }
    }
    std::cout << "summary: grasps " << grasps << ", tip bodies > 1 mm inside near their contact " << tip_inside
              << ", other links > 1 mm inside " << link_inside << ", contacts > 1 mm off their finger " << off << " of "
              << contacts << " (worst " << worst_off * 1e3 << " mm), deepest " << deepest * 1e3 << " mm\n";
  } catch (const std::exception& e) {
    std::cerr << "hand-recheck: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
