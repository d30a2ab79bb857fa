#pragma once
/// @file
/// What every fuzz target asserts of an output: no NaN or infinity anywhere, and nothing
/// but the documented exceptions. A violation aborts, which libFuzzer reports as a finding.

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

namespace grasp::fuzz {

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Every number in `j` is finite (nlohmann would print a NaN as null and hide it).
inline void CheckFinite(const nlohmann::json& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) Finding(where + ": a non-finite number");
  if (j.is_structured())
    for (const auto& [key, value] : j.items()) CheckFinite(value, where + "/" + key);
}

template <typename Derived>
void CheckFinite(const Eigen::MatrixBase<Derived>& m, const std::string& where) {
  if (!m.allFinite()) Finding(where + ": a non-finite entry");
}

/// Text for a reader contains no "nan" or "inf".
inline void CheckNoNanText(const std::string& text, const std::string& where) {
  for (const char* bad : {"nan", "NaN", "inf", "Inf", "NAN", "INF"})
    if (text.find(bad) != std::string::npos) Finding(where + ": '" + bad + "' in the text");
}

}  // namespace grasp::fuzz
