#include "stability/contact.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/stability/random_grasps.h"

namespace grasp::stability {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::vector<Contact> Valid() { return testing::MakeSymmetricExample({0.1, -25, -25, 50, 1, 10, 10, 1}); }

void ExpectRejected(const std::vector<Contact>& contacts, const std::string& part) {
  EXPECT_THAT([&] { ValidateContacts(contacts); },
              ThrowsMessage<std::invalid_argument>(HasSubstr(part)));
}

TEST(ContactTest, ValidGraspPasses) { EXPECT_NO_THROW(ValidateContacts(Valid())); }

TEST(ContactTest, BadContactsAreRejectedByName) {
  struct Case {
    const char* name;
    void (*mutate)(std::vector<Contact>&);
    const char* message;
  };
  const Case cases[] = {
      {"one contact", [](std::vector<Contact>& c) { c.resize(1); }, "at least 2 contacts; got 1"},
      {"NaN position", [](std::vector<Contact>& c) { c[1].p_OC.x() = NAN; }, "contacts[1].position"},
      {"Inf force", [](std::vector<Contact>& c) { c[2].f_C.y() = INFINITY; }, "contacts[2].force"},
      {"short normal", [](std::vector<Contact>& c) { c[1].nhat_C *= 0.99; }, "contacts[1].normal"},
      {"long direction", [](std::vector<Contact>& c) { c[0].d1_C *= 1.01; },
       "contacts[0].principal_direction"},
      {"direction not tangent",
       [](std::vector<Contact>& c) { c[2].d1_C = (c[2].d1_C + 0.1 * c[2].nhat_C).normalized(); },
       "is not tangent"},
      {"negative stiffness", [](std::vector<Contact>& c) { c[1].k_C[2] = -1; }, "contacts[1].stiffness"},
      {"pulling finger", [](std::vector<Contact>& c) { c[0].f_C = -c[0].f_C; }, "pulls the object"},
      {"conforming tip", [](std::vector<Contact>& c) { c[1].kappa_f = 25; }, "sum to zero"},
      {"NaN curvature", [](std::vector<Contact>& c) { c[0].kappa2 = NAN; }, "contacts[0].curvatures[1]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto contacts = Valid();
    c.mutate(contacts);
    ExpectRejected(contacts, c.message);
  }
}

TEST(ContactTest, SeedFrameIsRightHandedWithForcesInTheSpringFrame) {
  Contact c;
  c.p_OC = Eigen::Vector3d(1, 2, 3);
  c.nhat_C = Eigen::Vector3d(0, 0, 1);
  c.d1_C = Eigen::Vector3d(1, 0, 0);
  c.kappa1 = 5;
  c.kappa2 = 7;
  c.k_C = Eigen::Vector3d(100, 200, 300);
  c.f_C = Eigen::Vector3d(0.5, -0.25, -2);  // presses with 2 N, drags along ±d1, d2
  const SeedContact s = ToSeedContact(c, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(s.c, Eigen::Vector3d(0, 1, 2));
  EXPECT_EQ(s.r_z, Eigen::Vector3d(0, 1, 0));  // n × d1
  EXPECT_EQ(s.kappa_b, 5);                     // along r_y = d1
  EXPECT_EQ(s.kappa_a, 7);                     // along r_z = d2
  EXPECT_EQ(s.k_y, 200);
  EXPECT_EQ(s.k_z, 300);
  EXPECT_EQ(s.f_x, 2);
  EXPECT_EQ(s.f_y, -0.5);
  EXPECT_EQ(s.f_z, 0.25);
  EXPECT_NEAR(TangentialForce(c), std::hypot(0.5, 0.25), 1e-15);
  EXPECT_EQ(NormalForce(c), 2);
}

}  // namespace
}  // namespace grasp::stability
