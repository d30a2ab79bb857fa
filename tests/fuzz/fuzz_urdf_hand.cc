// libFuzzer target: a URDF hand (docs/hands.md) through grasp-plan's reader: the hand file
// (JSON) and the URDF it names, read by urdfdom and built by LoadUrdfHand() and
// UrdfHandModel(). The input is the hand file, a NUL byte, then the URDF's text. Bad input
// may only end in std::invalid_argument; an accepted hand is valid (ValidateHand()), its
// preshape within the limits, every link pose at it finite, its span finite and positive.
//
// The files: the URDF is written to a private temporary directory, in which the meshes of
// the four bundled hands (hands/*/meshes/...) appear under their own relative paths, and the
// hand file's "urdf" is set to it. A URDF that names any other mesh file is skipped: which
// files a URDF may name is the user's business, and the mesh readers have their own target
// (fuzz_mesh_import); here the fuzzer would only find the files of this machine.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/plan_json.h"
#include "planner/articulated_hand.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

namespace fs = std::filesystem;

/// The private directory with the bundled hands' meshes, made on first use.
struct Sandbox {
  fs::path dir;
  std::set<std::string> meshes;  ///< relative paths, as a URDF names them
  Sandbox() {
    std::string pattern = (fs::temp_directory_path() / "fuzz-urdf-XXXXXX").string();
    if (!mkdtemp(pattern.data())) grasp::fuzz::Finding("cannot make a temporary directory");
    dir = pattern;
    for (const auto& hand : fs::directory_iterator(fs::path(GRASP_SOURCE_DIR) / "hands")) {
      if (!fs::is_directory(hand.path() / "meshes")) continue;
      for (const auto& f : fs::recursive_directory_iterator(hand.path() / "meshes")) {
        if (!f.is_regular_file()) continue;
        const fs::path relative = fs::relative(f.path(), hand.path());
        fs::create_directories((dir / relative).parent_path());
        fs::create_symlink(f.path(), dir / relative);
        meshes.insert(relative.generic_string());
      }
    }
  }
  ~Sandbox() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

/// Every mesh the URDF's collision elements name is one of the sandbox's (urdfdom decodes
/// the attribute, entities and all, so this is the name the loader will open).
bool NamesOnlyBundledMeshes(const std::string& urdf, const Sandbox& box) {
  struct Quiet : console_bridge::OutputHandler {  // urdfdom's complaints: the loader reports them
    void log(const std::string&, console_bridge::LogLevel, const char*, int) override {}
  } quiet;
  console_bridge::useOutputHandler(&quiet);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(urdf);
  } catch (...) {
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) return true;
  for (const auto& [name, link] : model->links_) {
    if (!link) continue;
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::MESH) continue;
      const auto* mesh = dynamic_cast<const urdf::Mesh*>(c->geometry.get());
      if (mesh && box.meshes.count(mesh->filename) == 0) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Sandbox box;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\0');
  if (split == std::string::npos) return 0;
  const std::string urdf = input.substr(split + 1);
  nlohmann::json hand_file = nlohmann::json::parse(input.substr(0, split), nullptr, /*allow_exceptions=*/false);
  if (!hand_file.is_object()) return 0;
  if (!NamesOnlyBundledMeshes(urdf, box)) return 0;
  {
    std::ofstream out(box.dir / "hand.urdf", std::ios::binary | std::ios::trunc);
    out << urdf;
  }
  hand_file["urdf"] = "hand.urdf";
  const std::string source = (box.dir / "hand.json").string();
  grasp::planner::HandModel hand;
  try {
    hand = grasp::io::ParseHandJson(hand_file.dump(), source);
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& e) {
    grasp::fuzz::Finding(std::string("the URDF hand reader threw something other than invalid_argument: ") + e.what());
  }
  if (!hand.articulated) grasp::fuzz::Finding("a hand file with a urdf key gave a fingertip hand");
  try {
    grasp::planner::ValidateHand(hand);
  } catch (const std::invalid_argument& e) {
    grasp::fuzz::Finding(std::string("the reader accepted an invalid hand: ") + e.what());
  }
  const grasp::planner::ArticulatedHand& a = *hand.articulated;
  if (!a.WithinLimits(a.preshape)) grasp::fuzz::Finding("the preshape is outside the joint limits");
  std::vector<Eigen::Isometry3d> X;
  a.LinkPoses(a.preshape, &X);
  for (const Eigen::Isometry3d& x : X) grasp::fuzz::CheckFinite(x.matrix(), "link pose at the preshape");
  if (!(std::isfinite(hand.max_span) && hand.max_span > 0)) grasp::fuzz::Finding("the span is not finite and positive");
  grasp::fuzz::CheckFinite(grasp::io::HandToJson(hand), "hand json");
  return 0;
}
