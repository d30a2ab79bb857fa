#include "apps/grasp_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "tests/stability/random_grasps.h"

namespace grasp::io {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

json ValidGrasp() {
  return json::parse(R"({
    "reference_point": [0, 0, 0],
    "contacts": [
      {"position": [0.1, 0, 0], "normal": [1, 0, 0], "principal_direction": [0, 1, 0],
       "curvatures": [-25, -25], "fingertip_radius": 0.02, "stiffness": [1, 10, 10], "force": [-1, 0, 0]},
      {"position": [-0.1, 0, 0], "normal": [-1, 0, 0], "principal_direction": [0, 0, 1],
       "curvatures": [-25, -25], "fingertip_curvature": 50, "stiffness": [1, 10, 10], "force": [1, 0, 0]}
    ]})");
}

void ExpectError(const std::string& text, const std::string& part) {
  EXPECT_THAT([&] { ParseGraspJson(text, "g.json"); },
              ThrowsMessage<std::invalid_argument>(::testing::AllOf(StartsWith("g.json: "), HasSubstr(part))));
}

TEST(GraspJsonTest, ReadsTheDocumentedSchema) {
  const GraspInput g = ParseGraspJson(ValidGrasp().dump(), "g.json");
  ASSERT_EQ(g.contacts.size(), 2u);
  EXPECT_EQ(g.contacts[0].kappa_f, 50.0);  // from fingertip_radius 0.02 m
  EXPECT_EQ(g.contacts[1].kappa_f, 50.0);
  EXPECT_EQ(g.contacts[1].d1_C, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(g.contacts[0].k_C, Eigen::Vector3d(1, 10, 10));
  EXPECT_FALSE(g.characteristic_length.has_value());
  json no_ref = ValidGrasp();
  no_ref.erase("reference_point");
  EXPECT_EQ(ParseGraspJson(no_ref.dump(), "g.json").reference_point, Eigen::Vector3d::Zero());
}

TEST(GraspJsonTest, BadInputIsNamed) {
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  auto with = [](auto mutate) {
    json j = ValidGrasp();
    mutate(j);
    return j.dump();
  };
  const Case cases[] = {
      {"not JSON", "{\"contacts\": [", "not valid JSON"},
      {"empty", "", "not valid JSON"},
      {"array at top", "[1, 2]", "expected a JSON object at the top, got array"},
      {"missing contacts", with([](json& j) { j.erase("contacts"); }), "missing field \"contacts\""},
      {"contacts not array", with([](json& j) { j["contacts"] = 3; }), "contacts: expected an array, got number"},
      {"one contact", with([](json& j) { j["contacts"].erase(1); }), "at least 2 contacts; got 1"},
      {"unknown field", with([](json& j) { j["contacts"][1]["fingertip_radus"] = 1; }),
       "contacts[1].fingertip_radus: unknown field"},
      {"missing normal", with([](json& j) { j["contacts"][0].erase("normal"); }),
       "contacts[0]: missing field \"normal\""},
      {"string in vector", with([](json& j) { j["contacts"][0]["force"][2] = "0"; }),
       "contacts[0].force[2]: expected a number, got string"},
      {"short vector", with([](json& j) { j["contacts"][1]["stiffness"] = {1, 2}; }),
       "contacts[1].stiffness: expected an array of 3 numbers, got an array of 2"},
      {"overflow", "{\"contacts\": [{\"position\": [1e999, 0, 0]}]}", "not valid JSON (number overflow"},
      {"both tip fields", with([](json& j) { j["contacts"][0]["fingertip_curvature"] = 50; }),
       "fingertip_curvature or fingertip_radius, not both"},
      {"no tip field", with([](json& j) { j["contacts"][1].erase("fingertip_curvature"); }),
       "missing field \"fingertip_curvature\""},
      {"zero radius", with([](json& j) { j["contacts"][0]["fingertip_radius"] = 0; }),
       "contacts[0].fingertip_radius: must be > 0"},
      {"non-unit normal", with([](json& j) { j["contacts"][1]["normal"] = {-0.9, 0, 0}; }),
       "contacts[1].normal = [-0.9, 0, 0] is not unit length"},
      {"negative stiffness", with([](json& j) { j["contacts"][0]["stiffness"][0] = -1; }),
       "contacts[0].stiffness"},
      {"conforming", with([](json& j) { j["contacts"][1]["fingertip_curvature"] = 25; }), "sum to zero"},
      {"bad reference", with([](json& j) { j["reference_point"] = "origin"; }),
       "reference_point: expected an array of 3 numbers, got string"},
      {"bad length", with([](json& j) { j["characteristic_length"] = -1; }),
       "characteristic_length: must be > 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ExpectError(c.text, c.message);
  }
}

TEST(GraspJsonTest, ContactsRoundTripThroughTheInputSchema) {
  std::mt19937_64 rng(41);
  stability::testing::RandomGraspOptions o;
  o.contacts = 5;
  o.fingertip = stability::testing::Fingertip::kMixed;
  const auto contacts = stability::testing::RandomEquilibriumGrasp(rng, o);
  const json j = {{"contacts", ContactsToJson(contacts)}};
  const GraspInput back = ParseGraspJson(j.dump(), "roundtrip.json");
  ASSERT_EQ(back.contacts.size(), contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    EXPECT_EQ(back.contacts[i].p_OC, contacts[i].p_OC);  // doubles survive exactly
    EXPECT_EQ(back.contacts[i].f_C, contacts[i].f_C);
    EXPECT_EQ(back.contacts[i].kappa_f, contacts[i].kappa_f);
  }
  const auto a = stability::AnalyzeGrasp(contacts, Eigen::Vector3d::Zero());
  const auto b = stability::AnalyzeGrasp(back.contacts, Eigen::Vector3d::Zero());
  EXPECT_EQ(AnalysisToJson(a).dump(), AnalysisToJson(b).dump());
}

TEST(GraspJsonTest, AnalysisJsonHasTheDocumentedKeysAndNoNonFiniteNumbers) {
  const GraspInput g = ParseGraspJson(ValidGrasp().dump(), "g.json");
  const json out = AnalysisToJson(stability::AnalyzeGrasp(g.contacts, g.reference_point));
  for (const char* model : {"frictionless", "frictional"}) {
    SCOPED_TRACE(model);
    const json& m = out.at(model);
    EXPECT_EQ(m.at("hessian").size(), 6u);
    EXPECT_EQ(m.at("hessian")[0].size(), 6u);
    EXPECT_EQ(m.at("eigenvalues").size(), 6u);
    ASSERT_EQ(m.at("eigenvectors").size(), 6u);
    EXPECT_EQ(m.at("eigenvectors")[5].size(), 6u);
    EXPECT_TRUE(m.at("min_eigenvalue").is_number());
    EXPECT_TRUE(m.at("stable").is_boolean());
    EXPECT_TRUE(m.at("ranking_value").is_number());
  }
  EXPECT_TRUE(out.at("frictionless").at("slip_unstable_contacts").is_array());
  EXPECT_EQ(out.at("equilibrium_residual").at("force").size(), 3u);
  EXPECT_EQ(out.at("equilibrium_residual").at("moment").size(), 3u);
  EXPECT_TRUE(out.at("verdict").is_string());
  EXPECT_TRUE(out.at("spin_mode").is_array());  // two collinear contacts
  EXPECT_EQ(out.at("frictionless").at("hessian")[0][0].get<double>(),
            stability::AnalyzeGrasp(g.contacts, g.reference_point).frictionless.hessian(0, 0));
}

TEST(GraspJsonTest, SlipUnstableGraspIsReportedWithoutInfinity) {
  // Seed Grasp I: Eq. 21 fails at every contact.
  auto contacts = stability::testing::MakeSymmetricExample({0.1, 50, 50, 50, 1, 10, 10, 1});
  const json out = AnalysisToJson(stability::AnalyzeGrasp(contacts, Eigen::Vector3d::Zero()));
  EXPECT_EQ(out["frictionless"]["slip_unstable_contacts"], json::array({0, 1, 2}));
  EXPECT_TRUE(out["frictionless"]["ranking_value"].is_null());
  EXPECT_FALSE(out["frictionless"]["stable"].get<bool>());
  EXPECT_EQ(out["verdict"], "stable with friction");
  const std::string text = out.dump();
  EXPECT_EQ(text.find("inf"), std::string::npos);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  // Nor the text for a reader (found by fuzz_grasp_json: it printed "-inf").
  const std::string readable = FormatAnalysis(stability::AnalyzeGrasp(contacts, Eigen::Vector3d::Zero()));
  EXPECT_EQ(readable.find("inf"), std::string::npos);
  EXPECT_THAT(readable, HasSubstr("ranking value λ_min(H_L): none (a contact slips: Eq. 21 fails)"));
}

TEST(GraspJsonTest, BundledExamplesParse) {
  for (const char* name : {"seed_grasp_I", "seed_grasp_II", "seed_grasp_III", "pinch_2_fingers",
                           "frictional_4_fingers"}) {
    SCOPED_TRACE(name);
    const std::string path = std::string(GRASP_SOURCE_DIR) + "/examples/grasps/" + name + ".json";
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    std::stringstream text;
    text << in.rdbuf();
    const GraspInput g = ParseGraspJson(text.str(), path);
    const auto a = stability::AnalyzeGrasp(g.contacts, g.reference_point);
    EXPECT_TRUE(a.in_equilibrium);
  }
}

}  // namespace
}  // namespace grasp::io
