// The plan reader's validation (ValidatePlanJson, apps/plan_read.cc) on real plans: the fuzz
// target's seeds (tests/fuzz/corpus/plan_json/, written by grasp-plan and grasp-sim), each
// read as it is, and mutated as a user's or another version's file may be: every mutation
// that a reader would trip on is refused with a message naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/plan_json.h"

namespace grasp::io {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

const std::string kSeeds = std::string(GRASP_SOURCE_DIR) + "/tests/fuzz/corpus/plan_json/";

json Seed(const std::string& name) {
  std::ifstream in(kSeeds + name);
  std::stringstream text;
  text << in.rdbuf();
  return json::parse(text.str());
}

void ExpectRefused(const json& plan, const std::string& part) {
  EXPECT_THAT([&] { ParsePlanJson(plan.dump(), "p.json"); },
              ThrowsMessage<std::invalid_argument>(::testing::AllOf(StartsWith("p.json: "), HasSubstr(part))))
      << "expected a refusal naming: " << part;
}

TEST(PlanReadTest, EverySeedPlanReads) {
  int seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSeeds)) {
    if (entry.path().filename().string().rfind("finding-", 0) == 0) continue;  // past findings: refused or read
    const json plan = Seed(entry.path().filename().string());
    EXPECT_NO_THROW(ParsePlanJson(plan.dump(), entry.path().string())) << entry.path();
    ++seeds;
  }
  // fingertips (with friction, with a load and robust metrics, simulated, two fingers), 4 hands
  EXPECT_EQ(seeds, 8);
}

struct Mutation {
  const char* seed;
  const char* pointer;  ///< RFC 6901 path into the plan
  const char* value;    ///< JSON to set there, or nullptr to delete the field
  const char* message;  ///< what the refusal must name
};

// The mutations that made the Python layer raise KeyError, AttributeError or IndexError
// (issue 38), and their neighbours: every one is refused by the reader, naming the field.
const Mutation kMutations[] = {
    {"fingertips_friction.json", "/grasps/0/contacts/1/position", nullptr, "grasps[0].contacts[1]: missing field \"position\""},
    {"fingertips_friction.json", "/grasps/0/contacts/0/normal", nullptr, "grasps[0].contacts[0]: missing field \"normal\""},
    {"fingertips_friction.json", "/frictional_grasps/0/contacts/2/force", nullptr, "frictional_grasps[0].contacts[2]: missing field \"force\""},
    {"fingertips_friction.json", "/grasps/1/fingertip_centers", nullptr, "grasps[1]: missing field \"fingertip_centers\""},
    {"fingertips_friction.json", "/grasps/0/fingertip_centers/2", nullptr, "grasps[0].fingertip_centers: expected an array of 3, got an array of 2"},
    {"fingertips_friction.json", "/grasps/0/approach_directions/0", "[1, 0]", "grasps[0].approach_directions[0]: expected an array of 3 numbers"},
    {"fingertips_friction.json", "/grasps/0/normal_forces", "[]", "grasps[0].normal_forces: expected an array of 3 numbers"},
    {"fingertips_friction.json", "/grasps/0/frictionless", "null", "grasps[0].frictionless: expected an object, got null"},
    {"fingertips_friction.json", "/grasps/0/frictional/hessian/5", "null", "grasps[0].frictional.hessian[5]: expected an array of 6 numbers, got null"},
    {"fingertips_friction.json", "/grasps/0/frictionless/eigenvalues", "[1, 2, 3]", "grasps[0].frictionless.eigenvalues: expected an array of 6 numbers"},
    {"fingertips_friction.json", "/grasps/0/frictionless/force_range/stable_ranges", "{}", "grasps[0].frictionless.force_range.stable_ranges: expected an array"},
    {"fingertips_friction.json", "/grasps/0/frictionless/min_eigenvalue", "\"big\"", "grasps[0].frictionless.min_eigenvalue: expected a number, got string"},
    {"fingertips_friction.json", "/grasps/0/rank", "9223372036854775808", "grasps[0].rank: expected an integer in [1, 1]"},
    {"fingertips_friction.json", "/grasps/1/rank", "1", "grasps[1].rank: expected an integer in [2, 2]"},
    {"fingertips_friction.json", "/grasps/0/verdict", "\"stable\"", "grasps[0].verdict: \"stable\" is not one of"},
    {"fingertips_friction.json", "/grasps/0/spin_mode", "[0]", "grasps[0].spin_mode: expected an array of 6 numbers"},
    {"fingertips_friction.json", "/grasps/0/characteristic_length", "0", "grasps[0].characteristic_length: must be > 0"},
    {"fingertips_friction.json", "/grasps/0/contacts", "[]", "grasps[0].contacts"},
    {"fingertips_friction.json", "/recommended/0/rank", "99", "recommended[0].rank: expected an integer in [1, "},
    {"fingertips_friction.json", "/recommended/0/list", "\"best\"", "recommended[0].list: \"best\" is not one of"},
    {"fingertips_friction.json", "/recommended/0", "null", "recommended[0]: expected an object, got null"},
    {"fingertips_friction.json", "/frictional_grasps", "[]", "recommended"},
    {"fingertips_friction.json", "/status", "\"done\"", "status: \"done\" is not one of"},
    {"fingertips_friction.json", "/message", "null", "message: expected a string, got null"},
    {"fingertips_friction.json", "/warnings", "[1]", "warnings[0]: expected a string, got number"},
    {"fingertips_friction.json", "/mesh/file", "3", "mesh.file: expected a string, got number"},
    {"fingertips_friction.json", "/mesh/units_scale", "-1", "mesh.units_scale: must be > 0"},
    {"fingertips_friction.json", "/hand/fingers", "\"three\"", "hand.fingers: expected a number, got string"},
    {"fingertips_friction.json", "/hand/friction", "-0.5", "hand.friction: must be >= 0"},
    {"fingertips_friction.json", "/hand/table", "[]", "hand.table: expected an object, got array"},
    {"fingertips_friction.json", "/request/mass", "\"1 kg\"", "request.mass: expected a number, got string"},
    {"fingertips_friction.json", "/reference_point", "[0, 0]", "reference_point: expected an array of 3 numbers"},
    {"fingertips_friction.json", "/stats", "null", "stats: expected an object, got null"},
    {"fingertips_friction.json", "/stats/seconds/total", "\"fast\"", "stats.seconds.total: expected a number"},
    {"fingertips_friction.json", "/grasps", nullptr, "p.json: not a plan: missing field 'grasps'"},
    {"fingertips_friction.json", "/schema_version", "2", "schema_version: 2: written by a newer grasp-plan"},
    {"fingertips_friction.json", "/schema_version", "0", "schema_version: must be >= 1"},
    {"fingertips_load_robust.json", "/grasps/0/robustness/stable", "1e9", "grasps[0].robustness.stable: expected an integer in [0, "},
    {"fingertips_load_robust.json", "/grasps/0/robustness/ranking_value_q10", "[]", "grasps[0].robustness.ranking_value_q10: expected a number"},
    {"fingertips_load_robust.json", "/grasps/0/holds/holds_the_weight", "1", "grasps[0].holds.holds_the_weight: expected true or false"},
    {"fingertips_load_robust.json", "/load/force", "null", "load.force: expected an array of 3 numbers, got null"},
    {"fingertips_simulated.json", "/grasps/0/simulation/successes", "1000", "grasps[0].simulation.successes: expected an integer in [0, 10]"},
    {"franka.json", "/grasps/0/hand_pose/rotation", nullptr, "grasps[0].hand_pose: missing field \"rotation\""},
    {"franka.json", "/grasps/0/hand_pose/rotation", "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", "grasps[0].hand_pose.rotation: expected an array of 9 numbers, got an array of 3"},
    {"franka.json", "/grasps/0/hand_pose/rotation", "[2, 0, 0, 0, 1, 0, 0, 0, 1]", "grasps[0].hand_pose.rotation: is not a rotation"},
    {"franka.json", "/grasps/0/pregrasp_hand_pose", "null", "grasps[0].pregrasp_hand_pose: expected an object, got null"},
    {"franka.json", "/grasps/0/hand_pose", nullptr, "grasps[0]: missing field \"hand_pose\" (the plan's hand is a URDF hand)"},
    {"franka.json", "/hand/joint_order", "[\"panda_finger_joint1\"]", "hand.joint_order: does not name joint 'panda_finger_joint2' of the grasps"},
    {"franka.json", "/hand/joint_order", "[\"panda_finger_joint1\", \"panda_finger_joint2\", \"wrist\"]", "hand.joint_order: names joint 'wrist', which no grasp has"},
    {"franka.json", "/hand/joint_order", "[\"panda_finger_joint1\", \"panda_finger_joint1\"]", "hand.joint_order: names joint 'panda_finger_joint1' twice"},
    {"fingertips_friction.json", "/hand/joint_order", "[]", "hand.joint_order: in a plan whose hand is not a URDF hand"},
    {"fingertips_friction.json", "/hand/max_grip_force", "0", "hand.max_grip_force: must be > 0"},
    {"franka.json", "/grasps/0/joint_positions/panda_finger_joint1", nullptr, "grasps[0].joint_positions: no joint 'panda_finger_joint1'"},
    {"franka.json", "/grasps/0/joint_torques/panda_finger_joint1", "\"x\"", "grasps[0].joint_torques.panda_finger_joint1: expected a number"},
    {"franka.json", "/frictional_grasps/1/pregrasp_joint_positions/extra_joint", "0.1", "frictional_grasps[1].pregrasp_joint_positions.extra_joint: not a joint of the plan's other joint maps"},
    {"franka.json", "/grasps/0/finger_links", "[\"a\"]", "grasps[0].finger_links: expected an array of 2, got an array of 1"},
    {"franka.json", "/grasps/0/world/contact_positions", "{}", "grasps[0].world.contact_positions: expected an array of 2, got object"},
    {"franka.json", "/hand/urdf", nullptr, "grasps[0].hand_pose: in a plan whose hand is not a URDF hand"},
};

TEST(PlanReadTest, MutatedPlansAreRefusedNamingTheField) {
  for (const Mutation& m : kMutations) {
    SCOPED_TRACE(std::string(m.seed) + " " + m.pointer);
    json plan = Seed(m.seed);
    const json::json_pointer at(m.pointer);
    ASSERT_TRUE(plan.contains(at.parent_pointer())) << "the seed has no " << at.parent_pointer();
    if (m.value) {
      plan[at] = json::parse(m.value);
    } else {
      ASSERT_TRUE(plan.contains(at));
      json& parent = plan[at.parent_pointer()];
      if (parent.is_array()) parent.erase(std::stoul(at.back()));
      else parent.erase(at.back());
    }
    ExpectRefused(plan, m.message);
  }
}

// A number a double cannot hold (a plan edited by hand): the JSON parser's range, named.
TEST(PlanReadTest, ANumberOutOfRangeIsRefused) {
  std::string text = Seed("fingertips_friction.json").dump();
  const std::string key = "\"ranking_value\":";
  const std::size_t from = text.find(key) + key.size();
  text.replace(from, text.find_first_of(",}", from) - from, "1e999");
  EXPECT_THAT([&] { ParsePlanJson(text, "p.json"); },
              ThrowsMessage<std::invalid_argument>(StartsWith("p.json: not valid JSON")));
}

TEST(PlanReadTest, APlanWithoutSchemaVersionIsOfTheFirstSchema) {
  json plan = Seed("fingertips_friction.json");
  EXPECT_EQ(plan.at("schema_version"), kPlanSchemaVersion);
  plan.erase("schema_version");
  EXPECT_NO_THROW(ParsePlanJson(plan.dump(), "p.json"));
}

TEST(PlanReadTest, NotJsonOrNotAnObjectIsRefused) {
  EXPECT_THAT([] { ParsePlanJson("{\"status\": ", "p.json"); },
              ThrowsMessage<std::invalid_argument>(StartsWith("p.json: not valid JSON")));
  EXPECT_THAT([] { ParsePlanJson("[]", "p.json"); },
              ThrowsMessage<std::invalid_argument>(StartsWith("p.json: a plan is a JSON object, got array")));
}

}  // namespace
}  // namespace grasp::io
