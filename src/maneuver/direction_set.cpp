#include "maneuver/direction_set.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numbers>
#include <numeric>

#include "errors/input_error.h"

namespace cmgatlas {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void bad(const std::string& field, const std::string& spec, const std::string& rule) {
  throw InputError(field + " = \"" + spec + "\": " + rule);
}

long parse_long(const std::string& field, const std::string& spec, const std::string& text) {
  long v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) bad(field, spec, "\"" + text + "\" is not an integer");
  return v;
}

// Area of the spherical triangle (a, b, c) on the unit sphere (Van Oosterom–Strackee).
double spherical_triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double num = std::abs(a.dot(b.cross(c)));
  const double den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
  return 2.0 * std::atan2(num, den);
}

void make_latlong(DirectionSet& s, long step, const std::string& field) {
  s.kind = DirectionSet::Kind::kLatLong;
  s.lat_rows = static_cast<int>(180 / step + 1);
  s.lon_cols = static_cast<int>(360 / step);
  const double half = 0.5 * step * kDeg;
  for (int i = 0; i < s.lat_rows; ++i) {
    const double lat_deg = -90.0 + i * static_cast<double>(step);
    const double lat = lat_deg * kDeg;
    const bool pole = i == 0 || i == s.lat_rows - 1;
    // Band area between lat ± step/2 (clipped at the poles), shared by the row's directions.
    const double band =
        2.0 * std::numbers::pi *
        (std::sin(std::min(lat + half, std::numbers::pi / 2)) - std::sin(std::max(lat - half, -std::numbers::pi / 2)));
    const int n = pole ? 1 : s.lon_cols;
    for (int j = 0; j < n; ++j) {
      const double lon_deg = pole ? 0.0 : j * static_cast<double>(step);
      const double lon = lon_deg * kDeg;
      Eigen::Vector3d d =
          pole ? Eigen::Vector3d(0.0, 0.0, lat > 0 ? 1.0 : -1.0)
               : Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
      s.directions.push_back(d);
      s.area_weights.push_back(band / n / (4.0 * std::numbers::pi));
      s.cells.push_back(pole ? s.lon_cols : 1);
      s.latitude_deg.push_back(lat_deg);
      s.longitude_deg.push_back(lon_deg);
    }
  }
}

void make_fibonacci(DirectionSet& s, long n, const std::string& field) {
  s.kind = DirectionSet::Kind::kFibonacci;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (long i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / static_cast<double>(n);  // equal-area bands
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * static_cast<double>(i);
    s.directions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    s.area_weights.push_back(1.0 / static_cast<double>(n));
    s.cells.push_back(1);
  }
}

void make_icosphere(DirectionSet& s, long level, const std::string& field) {
  s.kind = DirectionSet::Kind::kIcosphere;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (long l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
  s.directions = v;
  s.area_weights.assign(v.size(), 0.0);
  for (const auto& tri : f) {
    const double a = spherical_triangle_area(v[tri[0]], v[tri[1]], v[tri[2]]) / 3.0;
    for (int k : tri) s.area_weights[k] += a;
  }
  for (double& w : s.area_weights) w /= 4.0 * std::numbers::pi;
  s.cells.assign(v.size(), 1);
  s.triangles = std::move(f);
}

}  // namespace

int DirectionSet::total_cells() const { return std::accumulate(cells.begin(), cells.end(), 0); }

namespace {

struct SetSpec {
  std::string kind;
  long arg = 0;
};

// The kind and its argument, with the argument's range checked: everything a spec can get wrong, without building.
SetSpec parse_spec(const std::string& spec, const std::string& field) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) bad(field, spec, "expected latlong:STEP_DEG, fibonacci:N or icosphere:LEVEL");
  SetSpec p{spec.substr(0, colon), 0};
  if (p.kind != "latlong" && p.kind != "fibonacci" && p.kind != "icosphere")
    bad(field, spec, "unknown direction set \"" + p.kind + "\"; expected latlong, fibonacci or icosphere");
  p.arg = parse_long(field, spec, spec.substr(colon + 1));
  if (p.kind == "latlong" && (p.arg <= 0 || p.arg > 180 || 180 % p.arg != 0))
    bad(field, spec, "STEP_DEG must be a positive divisor of 180");
  if (p.kind == "fibonacci" && (p.arg < 1 || p.arg > 10'000'000)) bad(field, spec, "N must be in [1, 10000000]");
  if (p.kind == "icosphere" && (p.arg < 0 || p.arg > 7)) bad(field, spec, "LEVEL must be in [0, 7]");
  return p;
}

}  // namespace

void validate_direction_set_spec(const std::string& spec, const std::string& field) { parse_spec(spec, field); }

size_t direction_count(const std::string& spec, const std::string& field) {
  const SetSpec p = parse_spec(spec, field);
  const auto n = static_cast<size_t>(p.arg);
  if (p.kind == "latlong") return (180 / n - 1) * (360 / n) + 2;
  if (p.kind == "fibonacci") return n;
  return 10 * (size_t{1} << (2 * n)) + 2;
}

double map_memory_bytes(size_t directions, size_t angles, bool optimal) {
  const double cells = static_cast<double>(directions) * static_cast<double>(angles);
  return kMapBaseBytes + kMapBytesPerDirection * static_cast<double>(directions) +
         cells * (kMapBytesPerCell + (optimal ? kOptimalBytesPerCell : 0.0));
}

void validate_map_memory(const std::string& spec, size_t angles, bool optimal, double available_bytes,
                         const std::string& limit_name, const std::string& field) {
  const size_t directions = direction_count(spec, field);
  const double need = map_memory_bytes(directions, angles, optimal);
  if (need <= available_bytes) return;
  auto gb = [](double bytes) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g GB", bytes / 1e9);
    return std::string(b);
  };
  bad(field, spec,
      std::to_string(directions) + " directions x " + std::to_string(angles) + " angles" +
          (optimal ? " with the optimal solves" : "") + " need about " + gb(need) + ", more than the " +
          gb(available_bytes) + " this machine has (" + limit_name + "); use a coarser grid or fewer angles");
}

bool same_direction(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() <= 1e-9; }

DirectionSet make_direction_set(const std::string& spec, const std::string& field) {
  const SetSpec p = parse_spec(spec, field);
  DirectionSet s;
  s.spec = spec;
  if (p.kind == "latlong")
    make_latlong(s, p.arg, field);
  else if (p.kind == "fibonacci")
    make_fibonacci(s, p.arg, field);
  else
    make_icosphere(s, p.arg, field);
  return s;
}

std::vector<ContinuationChain> continuation_chains(const std::vector<Eigen::Vector3d>& directions,
                                                   const std::vector<size_t>& subset, int chains) {
  // Prim's order over the subset: each next direction is the unvisited one nearest (largest dot) to a visited one.
  const size_t n = subset.size();
  std::vector<size_t> order, parent_of(n, SIZE_MAX);
  std::vector<double> best_dot(n, -2.0);
  std::vector<bool> visited(n, false);
  for (size_t step = 0; step < n; ++step) {
    size_t next = SIZE_MAX;
    for (size_t i = 0; i < n; ++i)
      if (!visited[i] && (next == SIZE_MAX || best_dot[i] > best_dot[next])) next = i;
    visited[next] = true;
    order.push_back(next);
    for (size_t i = 0; i < n; ++i) {
      if (visited[i]) continue;
      const double dot = directions[subset[i]].dot(directions[subset[next]]);
      if (dot > best_dot[i]) best_dot[i] = dot, parent_of[i] = next;
    }
  }
  // Contiguous pieces of that order; a parent outside the piece becomes the nearest earlier direction inside it.
  std::vector<ContinuationChain> out;
  const size_t count = std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(std::max(chains, 1)), n));
  for (size_t c = 0; c < count && n > 0; ++c) {
    const size_t lo = c * n / count, hi = (c + 1) * n / count;
    ContinuationChain chain;
    std::vector<size_t> position(n, SIZE_MAX);  // subset index -> position in this chain
    for (size_t k = lo; k < hi; ++k) {
      const size_t i = order[k];
      int parent = -1;
      if (parent_of[i] != SIZE_MAX && position[parent_of[i]] != SIZE_MAX) {
        parent = static_cast<int>(position[parent_of[i]]);
      } else {
        double best = -2.0;
        for (size_t p = 0; p < chain.directions.size(); ++p) {
          const double dot = directions[subset[i]].dot(directions[chain.directions[p]]);
          if (dot > best) best = dot, parent = static_cast<int>(p);
        }
      }
      position[i] = chain.directions.size();
      chain.directions.push_back(subset[i]);
      chain.parent.push_back(parent);
    }
    out.push_back(std::move(chain));
  }
  return out;
}

std::vector<ContinuationChain> map_continuation_chains(const std::vector<Eigen::Vector3d>& directions) {
  std::vector<size_t> all(directions.size());
  for (size_t d = 0; d < all.size(); ++d) all[d] = d;
  return continuation_chains(directions, all, kMapChains);
}

std::vector<int> map_chain_of_directions(const std::vector<Eigen::Vector3d>& directions) {
  std::vector<int> chain_of(directions.size(), 0);
  const std::vector<ContinuationChain> chains = map_continuation_chains(directions);
  for (size_t c = 0; c < chains.size(); ++c)
    for (size_t d : chains[c].directions) chain_of[d] = static_cast<int>(c);
  return chain_of;
}

}  // namespace cmgatlas
