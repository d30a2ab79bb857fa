#include "planner/hand_model.h"

#include "planner/articulated_hand.h"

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
  RequirePositive("max_span", hand.max_span);
  // Two tips must fit within the span: a radius given in mm (10 for 10 mm) fails here, by
  // its own name, before the fields that follow it.
  if (2 * hand.tip_radius >= hand.max_span) {
    std::ostringstream rule;
    rule << "two fingertips of this radius do not fit within hand.max_span = " << hand.max_span
         << " m (lengths are in metres: 10 mm is 0.01)";
    Fail("tip_radius", hand.tip_radius, rule.str());
  }
  if (hand.tip_curvature && (!std::isfinite(*hand.tip_curvature)))
    Fail("tip_curvature", *hand.tip_curvature, "must be finite");
  for (int i = 0; i < 3; ++i) RequirePositive("stiffness[" + std::to_string(i) + "]", hand.stiffness[i]);
  RequirePositive("grip_force", hand.grip_force);
  if (hand.max_grip_force && !(std::isfinite(*hand.max_grip_force) && *hand.max_grip_force >= hand.grip_force)) {
    std::ostringstream rule;
    rule << "must be a finite force (N) of at least grip_force (" << hand.grip_force << " N)";
    Fail("max_grip_force", *hand.max_grip_force, rule.str());
  }
  // A derived field is named as derived, so that a user who never set it sees why.
  const std::string link_field = hand.link_radius ? "link_radius" : "link_radius (default 0.7 × tip_radius)";
  const std::string spacing_field = hand.min_spacing ? "min_spacing" : "min_spacing (default 2.2 × tip_radius)";
  RequirePositive(link_field, hand.finger_link_radius());
  if (hand.finger_link_radius() >= hand.tip_radius) {
    std::ostringstream rule;
    rule << "must be below tip_radius (" << hand.tip_radius << " m)";
    Fail(link_field, hand.finger_link_radius(), rule.str());
  }
  if (!std::isfinite(hand.link_length) || hand.link_length < 0)
    Fail("link_length", hand.link_length, "must be a finite number ≥ 0");
  if (!std::isfinite(hand.min_tip_spacing()) || hand.min_tip_spacing() < 2 * hand.tip_radius)
    Fail(spacing_field, hand.min_tip_spacing(), "must be at least 2 × tip_radius (the tips would overlap)");
  if (hand.min_tip_spacing() >= hand.max_span) {
    std::ostringstream rule;
    rule << "must be below max_span (" << hand.max_span << " m)";
    Fail(spacing_field, hand.min_tip_spacing(), rule.str());
  }
  if (hand.friction && (!std::isfinite(*hand.friction) || *hand.friction < 0))
    Fail("friction", *hand.friction, "must be a finite number ≥ 0");
  if (hand.articulated && hand.fingers != static_cast<int>(hand.articulated->fingers.size())) {
    std::ostringstream rule;
    rule << "must equal the articulated hand's " << hand.articulated->fingers.size() << " fingers";
    Fail("fingers", hand.fingers, rule.str());
  }
  if (hand.table) {
    const double norm = hand.table->nhat.norm();
    if (!hand.table->nhat.allFinite() || std::abs(norm - 1) > 1e-6)
      Fail("table.normal (its norm)", norm, "must be a unit vector");
    if (!std::isfinite(hand.table->offset)) Fail("table.offset", hand.table->offset, "must be finite");
  }
}

}  // namespace grasp::planner
