#pragma once
// Internal to src/config: how its messages print numbers.

#include <charconv>
#include <string>

#include <Eigen/Dense>

namespace cmgatlas::config_internal {

/// The shortest text that reads back to v, with ".0" on integral values (as TOML prints floats): 0.05, 30.0, 1e-06.
inline std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// "[a, b, c]", each as number_text.
template <typename Vec>
std::string vector_text(const Vec& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number_text(v[i]);
  return s + "]";
}

/// "[[row 0], [row 1], [row 2]]", each as vector_text.
inline std::string matrix_text(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) s += (r ? ", " : "") + vector_text(Eigen::Vector3d(m.row(r).transpose()));
  return s + "]";
}

}  // namespace cmgatlas::config_internal
