#include "stability/contact.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace grasp::stability {
namespace {

std::string Name(std::size_t i, const char* field) {
  return "contacts[" + std::to_string(i) + "]." + field;
}

std::string Format(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(9);
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

void CheckFinite(std::size_t i, const char* field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) Fail(Name(i, field) + " = " + Format(v) + " has a non-finite entry");
}

void CheckFinite(std::size_t i, const char* field, double x) {
  if (!std::isfinite(x)) Fail(Name(i, field) + " = " + std::to_string(x) + " is not finite");
}

void CheckUnit(std::size_t i, const char* field, const Eigen::Vector3d& v) {
  const double norm = v.norm();
  if (std::abs(norm - 1.0) > kUnitVectorTolerance) {
    std::ostringstream out;
    out << Name(i, field) << " = " << Format(v) << " is not unit length (|v| = " << norm
        << ", tolerance " << kUnitVectorTolerance << ")";
    Fail(out.str());
  }
}

void CheckCurvatureSum(std::size_t i, const char* field, double kappa, double kappa_f) {
  if (std::abs(kappa + kappa_f) <= kCurvatureSumTolerance * (std::abs(kappa) + std::abs(kappa_f))) {
    std::ostringstream out;
    out << Name(i, field) << " = " << kappa << " and fingertip_curvature = " << kappa_f
        << " sum to zero: the fingertip conforms exactly to the surface and the contact point "
           "is undetermined";
    Fail(out.str());
  }
}

void CheckStiffnessMatrix(std::size_t i, const Eigen::Matrix3d& K) {
  if (!K.allFinite()) Fail(Name(i, "stiffness_matrix") + " has a non-finite entry");
  const double size = K.cwiseAbs().maxCoeff();
  const double asymmetry = (K - K.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > kStiffnessMatrixTolerance * size) {
    std::ostringstream out;
    out << Name(i, "stiffness_matrix") << " is not symmetric (max |K - K^T| = " << asymmetry
        << " N/m, max |K| = " << size << " N/m)";
    Fail(out.str());
  }
  const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(K, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(lambda[0] > kStiffnessMatrixTolerance * lambda[2])) {
    std::ostringstream out;
    out << Name(i, "stiffness_matrix") << " is not positive definite (eigenvalues " << Format(lambda)
        << " N/m)";
    Fail(out.str());
  }
}

}  // namespace

void ValidateContacts(const std::vector<Contact>& contacts) {
  if (contacts.size() < 2) {
    Fail("a grasp needs at least 2 contacts; got " + std::to_string(contacts.size()));
  }
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    CheckFinite(i, "position", c.p_OC);
    CheckFinite(i, "normal", c.nhat_C);
    CheckFinite(i, "principal_direction", c.d1_C);
    CheckFinite(i, "curvatures[0]", c.kappa1);
    CheckFinite(i, "curvatures[1]", c.kappa2);
    CheckFinite(i, "fingertip_curvature", c.kappa_f);
    CheckFinite(i, "stiffness", c.k_C);
    CheckFinite(i, "force", c.f_C);
    CheckUnit(i, "normal", c.nhat_C);
    CheckUnit(i, "principal_direction", c.d1_C);
    const double cosine = c.nhat_C.dot(c.d1_C);
    if (std::abs(cosine) > kUnitVectorTolerance) {
      std::ostringstream out;
      out << Name(i, "principal_direction") << " = " << Format(c.d1_C)
          << " is not tangent to normal " << Format(c.nhat_C) << " (|n·d| = " << std::abs(cosine)
          << ", tolerance " << kUnitVectorTolerance << ")";
      Fail(out.str());
    }
    for (int j = 0; j < 3; ++j) {
      if (c.k_C[j] < 0.0) {
        Fail(Name(i, "stiffness") + " = " + Format(c.k_C) + " has a negative entry");
      }
    }
    if (c.K_C) CheckStiffnessMatrix(i, *c.K_C);
    if (c.f_C.dot(c.nhat_C) > 0.0) {
      std::ostringstream out;
      out << Name(i, "force") << " = " << Format(c.f_C)
          << " pulls the object (f·n = " << c.f_C.dot(c.nhat_C)
          << " > 0 along the outward normal); a finger can only push";
      Fail(out.str());
    }
    CheckCurvatureSum(i, "curvatures[0]", c.kappa1, c.kappa_f);
    CheckCurvatureSum(i, "curvatures[1]", c.kappa2, c.kappa_f);
  }
}

SeedContact ToSeedContact(const Contact& contact, const Eigen::Vector3d& p_ref) {
  SeedContact s;
  s.c = contact.p_OC - p_ref;
  s.r_x = contact.nhat_C;
  s.r_y = contact.d1_C;
  s.r_z = contact.nhat_C.cross(contact.d1_C);
  s.kappa_b = contact.kappa1;
  s.kappa_a = contact.kappa2;
  s.kappa_f = contact.kappa_f;
  if (contact.K_C) {
    Eigen::Matrix3d R_f;
    R_f << s.r_x, s.r_y, s.r_z;
    s.K = R_f.transpose() * *contact.K_C * R_f;
    s.K = 0.5 * (s.K + s.K.transpose()).eval();
    s.coupled = true;
  } else {
    s.K = contact.k_C.asDiagonal();
  }
  s.k_x = s.K(0, 0);
  s.k_y = s.K(1, 1);
  s.k_z = s.K(2, 2);
  s.f_x = -contact.f_C.dot(s.r_x);
  s.f_y = -contact.f_C.dot(s.r_y);
  s.f_z = -contact.f_C.dot(s.r_z);
  return s;
}

double NormalForce(const Contact& contact) { return -contact.f_C.dot(contact.nhat_C); }

double TangentialForce(const Contact& contact) {
  return (contact.f_C - contact.f_C.dot(contact.nhat_C) * contact.nhat_C).norm();
}

}  // namespace grasp::stability
