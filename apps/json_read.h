#pragma once
/// @file
/// Strict reading of JSON input files: every message names the file and the field
/// ("hand.json: tip_radius: expected a number, got string").

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

namespace grasp::io::json_read {

using nlohmann::json;

[[noreturn]] inline void Fail(const std::string& source, const std::string& path, const std::string& what) {
  throw std::invalid_argument(source + ": " + (path.empty() ? "" : path + ": ") + what);
}

inline std::string TypeName(const json& j) { return j.type_name(); }

inline double ReadNumber(const json& j, const std::string& source, const std::string& path) {
  if (!j.is_number()) Fail(source, path, "expected a number, got " + TypeName(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) Fail(source, path, "is not a finite number");
  return x;
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const json& j, const std::string& source,
                                       const std::string& path) {
  if (!j.is_array() || j.size() != N) {
    Fail(source, path, "expected an array of " + std::to_string(N) + " numbers, got " +
                           (j.is_array() ? "an array of " + std::to_string(j.size()) : TypeName(j)));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = ReadNumber(j[i], source, path + "[" + std::to_string(i) + "]");
  return v;
}

/// A 3×3 matrix as a list of 3 rows of 3 numbers.
inline Eigen::Matrix3d ReadMatrix3(const json& j, const std::string& source, const std::string& path) {
  if (!j.is_array() || j.size() != 3) {
    Fail(source, path, "expected a 3x3 matrix as 3 rows of 3 numbers, got " +
                           (j.is_array() ? "an array of " + std::to_string(j.size()) : TypeName(j)));
  }
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = ReadVector<3>(j[r], source, path + "[" + std::to_string(r) + "]").transpose();
  return m;
}

/// Refuses a matrix that is not a rotation: orthonormal with determinant 1, within 1e-6.
inline void CheckRotation(const Eigen::Matrix3d& R, const std::string& source, const std::string& path) {
  const double orthonormal = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormal <= 1e-6) || !(std::abs(R.determinant() - 1) <= 1e-6))
    Fail(source, path, "is not a rotation (orthonormal, determinant 1, within 1e-6)");
}

inline void CheckKeys(const json& object, const std::set<std::string>& allowed, const std::string& source,
               const std::string& path) {
  for (const auto& item : object.items()) {
    if (!allowed.count(item.key())) {
      Fail(source, path.empty() ? item.key() : path + "." + item.key(), "unknown field");
    }
  }
}

inline const json& Require(const json& object, const char* key, const std::string& source,
                    const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) Fail(source, path, std::string("missing field \"") + key + "\"");
  return *it;
}

}  // namespace grasp::io::json_read
