// libFuzzer target: a hand file (docs/grasp-plan.md) through grasp-plan's reader. Bad input
// may only end in std::invalid_argument; an accepted hand is valid (ValidateHand()), finite,
// and reads back to itself from HandToJson().
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "apps/plan_json.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A URDF hand file names files to read (the URDF, its meshes): that is file loading, not
  // this reader's text, and a path the fuzzer makes up could name a device. Fingertip hands only.
  const nlohmann::json probe = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (probe.is_object() && probe.contains("urdf")) return 0;
  grasp::planner::HandModel hand;
  try {
    hand = grasp::io::ParseHandJson(text, "fuzz-hand.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  try {
    grasp::planner::ValidateHand(hand);
  } catch (const std::invalid_argument& e) {
    grasp::fuzz::Finding(std::string("the reader accepted an invalid hand: ") + e.what());
  }
  const nlohmann::json j = grasp::io::HandToJson(hand);
  grasp::fuzz::CheckFinite(j, "hand json");
  grasp::planner::HandModel again;
  try {
    again = grasp::io::ParseHandJson(j.dump(), "round-trip");
  } catch (const std::invalid_argument& e) {
    grasp::fuzz::Finding(std::string("HandToJson() output does not read back: ") + e.what());
  }
  if (grasp::io::HandToJson(again) != j) grasp::fuzz::Finding("the hand changed on a round trip");
  return 0;
}
