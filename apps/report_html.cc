#include "apps/report_html.h"

#include <Eigen/Geometry>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apps/plan_json.h"
#include "apps/report_assets.h"

namespace grasp::io {
namespace {

using nlohmann::json;

/// RFC 4648 base64 of `size` bytes.
std::string Base64(const void* data, std::size_t size) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v = bytes[i] << 16 | (i + 1 < size ? bytes[i + 1] << 8 : 0) | (i + 2 < size ? bytes[i + 2] : 0);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += i + 1 < size ? kAlphabet[v >> 6 & 63] : '=';
    out += i + 2 < size ? kAlphabet[v & 63] : '=';
  }
  return out;
}

/// {"positions": base64 float32 xyz..., "indices": base64 uint32 abc...} of a mesh moved by X.
json MeshArrays(const geometry::TriangleMesh& mesh, const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity()) {
  std::vector<float> positions;
  positions.reserve(static_cast<std::size_t>(3 * mesh.num_vertices()));
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = X * Eigen::Vector3d(mesh.V.row(v));
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(p[k]));
  }
  std::vector<std::uint32_t> indices;
  indices.reserve(static_cast<std::size_t>(3 * mesh.num_faces()));
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(mesh.F(f, k)));
  return {{"positions", Base64(positions.data(), positions.size() * sizeof(float))},
          {"indices", Base64(indices.data(), indices.size() * sizeof(std::uint32_t))}};
}

/// Per link body of `hand` (in the order of `bodies`), its pose in O for a grasp's palm pose
/// and joint positions, as 16 numbers column-major (three.js's Matrix4.fromArray).
json LinkPoses(const planner::ArticulatedHand& hand, const json& grasp, const std::string& where) {
  Eigen::VectorXd x(hand.num_variables());
  const json& q = grasp.at("joint_positions");
  for (int k = 0; k < hand.num_variables(); ++k) {
    const std::string& name = hand.joints[static_cast<std::size_t>(hand.variables[static_cast<std::size_t>(k)].joint)].name;
    if (!q.contains(name)) throw std::invalid_argument(where + ".joint_positions: no joint '" + name + "' of the hand");
    x[k] = q.at(name).get<double>();
  }
  std::vector<Eigen::Isometry3d> X_BL;
  hand.LinkPoses(x, &X_BL);
  const Eigen::Isometry3d X_OB = PoseFromJson(grasp.at("hand_pose")) * hand.X_BP.inverse();
  json poses = json::array();
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const planner::LinkBody& body : hand.links[l].bodies) {
      const Eigen::Matrix4d X = (X_OB * X_BL[l] * body.X_LS).matrix();
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) poses.push_back(X(r, c));
    }
  return poses;
}

/// The template with each @NAME@ placeholder replaced by its value, in one pass from left to
/// right: the values (scripts, data) are never searched for placeholders.
std::string Render(const std::string& page, const std::vector<std::pair<std::string, const std::string*>>& values) {
  std::string out;
  out.reserve(page.size() + [&] {
    std::size_t n = 0;
    for (const auto& v : values) n += v.second->size();
    return n;
  }());
  std::size_t from = 0;
  while (true) {
    std::size_t best = std::string::npos;
    const std::pair<std::string, const std::string*>* which = nullptr;
    for (const auto& v : values) {
      const std::size_t at = page.find(v.first, from);
      if (at < best) {
        best = at;
        which = &v;
      }
    }
    if (!which) break;
    out.append(page, from, best - from);
    out += *which->second;
    from = best + which->first.size();
  }
  out.append(page, from, std::string::npos);
  return out;
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string PlanReportHtml(const json& plan, const geometry::TriangleMesh& mesh, const planner::ArticulatedHand* hand) {
  json data = {{"plan", plan}, {"mesh", MeshArrays(mesh)}};
  if (hand) {
    json bodies = json::array();
    for (const planner::HandLink& link : hand->links)
      for (const planner::LinkBody& body : link.bodies) {
        json b = MeshArrays(body.shape.triangles());
        b["link"] = link.name;
        bodies.push_back(std::move(b));
      }
    json poses = json::object();
    for (const char* list : {"grasps", "frictional_grasps"}) {
      json per_grasp = json::array();
      const json& grasps = plan.at(list);
      for (std::size_t g = 0; g < grasps.size(); ++g)
        per_grasp.push_back(grasps[g].contains("hand_pose")
                                ? LinkPoses(*hand, grasps[g], std::string(list) + "[" + std::to_string(g) + "]")
                                : json());
      poses[list] = std::move(per_grasp);
    }
    data["hand"] = {{"bodies", std::move(bodies)}, {"poses", std::move(poses)}};
  }
  // JSON inside <script>: "</" would end the element; "<\/" is the same JSON string.
  std::string embedded = data.dump();
  for (std::size_t at = embedded.find("</"); at != std::string::npos; at = embedded.find("</", at + 3))
    embedded.replace(at, 2, "<\\/");
  const std::string title = HtmlEscape("Grasps of " + plan.at("mesh").value("file", std::string("mesh")) + " — " +
                                       plan.value("status", std::string()));
  const std::string three = report_assets::kThree, orbit = report_assets::kOrbitControls,
                    viewer = report_assets::kViewer;
  return Render(report_assets::kPage,
                {{"@TITLE@", &title}, {"@DATA@", &embedded}, {"@THREE@", &three}, {"@ORBIT@", &orbit},
                 {"@VIEWER@", &viewer}});
}

}  // namespace grasp::io
