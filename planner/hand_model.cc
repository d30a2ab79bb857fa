#include "planner/hand_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace grasp::planner {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream out;
  out << "hand." << field << " = " << value << ": " << rule;
  throw std::invalid_argument(out.str());
}

void RequirePositive(const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0) Fail(field, value, "must be a finite number > 0");
}

}  // namespace

void ValidateHand(const HandModel& hand) {
  if (hand.fingers < 2 || hand.fingers > 5) Fail("fingers", hand.fingers, "must be 2 to 5");
  RequirePositive("tip_radius", hand.tip_radius);
  if (hand.tip_curvature && (!std::isfinite(*hand.tip_curvature)))
    Fail("tip_curvature", *hand.tip_curvature, "must be finite");
  for (int i = 0; i < 3; ++i) RequirePositive("stiffness[" + std::to_string(i) + "]", hand.stiffness[i]);
  RequirePositive("grip_force", hand.grip_force);
  RequirePositive("link_radius", hand.link_radius);
  if (hand.link_radius >= hand.tip_radius)
    Fail("link_radius", hand.link_radius, "must be below tip_radius (" + std::to_string(hand.tip_radius) + " m)");
  if (!std::isfinite(hand.link_length) || hand.link_length < 0)
    Fail("link_length", hand.link_length, "must be a finite number ≥ 0");
  RequirePositive("max_span", hand.max_span);
  if (!std::isfinite(hand.min_spacing) || hand.min_spacing < 2 * hand.tip_radius)
    Fail("min_spacing", hand.min_spacing, "must be at least 2 × tip_radius (the tips would overlap)");
  if (hand.min_spacing >= hand.max_span)
    Fail("min_spacing", hand.min_spacing, "must be below max_span");
  if (hand.friction && (!std::isfinite(*hand.friction) || *hand.friction < 0))
    Fail("friction", *hand.friction, "must be a finite number ≥ 0");
  if (hand.table) {
    const double norm = hand.table->nhat.norm();
    if (!hand.table->nhat.allFinite() || std::abs(norm - 1) > 1e-6)
      Fail("table.normal (its norm)", norm, "must be a unit vector");
    if (!std::isfinite(hand.table->offset)) Fail("table.offset", hand.table->offset, "must be finite");
  }
}

}  // namespace grasp::planner
