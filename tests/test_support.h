#pragma once

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Dense>

namespace cmgatlas::test {

/// A fixed-seed generator so that every run checks the same cases.
inline std::mt19937_64& rng() {
  static std::mt19937_64 g(20261213);
  return g;
}

inline double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng()); }

inline Eigen::Vector3d random_unit_vector() {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng()), n(rng()), n(rng()));
  return v.normalized();
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace cmgatlas::test
