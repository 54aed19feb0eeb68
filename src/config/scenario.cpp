#include "config/scenario.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "maneuver/direction_set.h"

namespace cmgatlas {
namespace {

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep TOML floats floats
  return s;
}

template <typename Vec>
std::string vec(const Vec& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

std::string mat(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) s += (r ? ", " : "") + vec(Eigen::Vector3d(m.row(r).transpose()));
  return s + "]";
}

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& rule) {
  throw InputError(source + ": " + key + ": " + rule);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

double as_number(const toml::node& n, const std::string& source, const std::string& key) {
  if (auto v = n.value<double>(); v && (n.is_integer() || n.is_floating_point())) return *v;
  fail(source, key, "expected a number, got " + type_name(n));
}

std::vector<double> as_numbers(const toml::node& n, const std::string& source, const std::string& key, size_t len) {
  const toml::array* arr = n.as_array();
  if (!arr) fail(source, key, "expected an array of numbers, got " + type_name(n));
  if (len && arr->size() != len)
    fail(source, key, "expected " + std::to_string(len) + " numbers, got " + std::to_string(arr->size()));
  std::vector<double> out;
  for (size_t i = 0; i < arr->size(); ++i)
    out.push_back(as_number(*arr->get(i), source, key + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::Matrix3d as_matrix3(const toml::node& n, const std::string& source, const std::string& key) {
  const toml::array* arr = n.as_array();
  if (!arr || arr->size() != 3) fail(source, key, "expected a 3x3 array of numbers");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const std::vector<double> row = as_numbers(*arr->get(r), source, key + "[" + std::to_string(r) + "]", 3);
    for (int c = 0; c < 3; ++c) m(r, c) = row[c];
  }
  return m;
}

std::vector<Eigen::Vector3d> as_vectors3(const toml::node& n, const std::string& source, const std::string& key) {
  const toml::array* arr = n.as_array();
  if (!arr) fail(source, key, "expected an array of rows of 3 numbers, got " + type_name(n));
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < arr->size(); ++i)
    out.push_back(Eigen::Map<const Eigen::Vector3d>(
        as_numbers(*arr->get(i), source, key + "[" + std::to_string(i) + "]", 3).data()));
  return out;
}

std::string as_string(const toml::node& n, const std::string& source, const std::string& key) {
  if (auto v = n.value<std::string>(); v && n.is_string()) return *v;
  fail(source, key, "expected a string, got " + type_name(n));
}

// Visits every key of a table; unknown keys are errors.
template <typename F>
void for_each_key(const toml::table& t, const std::string& source, const std::string& prefix,
                  const std::set<std::string>& known, F&& f) {
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    if (!known.count(key)) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      fail(source, full, "unknown key (known here: " + list + ")");
    }
    f(key, full, v);
  }
}

const toml::table& as_table(const toml::node& n, const std::string& source, const std::string& key) {
  if (const toml::table* t = n.as_table()) return *t;
  fail(source, key, "expected a table, got " + type_name(n));
}

bool is_spd(const Eigen::Matrix3d& m) {
  if (!m.allFinite()) return false;
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff())) return false;
  Eigen::LLT<Eigen::Matrix3d> llt(m);
  return llt.info() == Eigen::Success &&
         Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().minCoeff() > 0.0;
}

}  // namespace

std::vector<std::string> preset_names() { return {"table2", "table5"}; }

Scenario builtin_scenario(const std::string& preset) {
  Scenario s;  // the member defaults are Table 2, with the Table 5 control gains and Eq. 58
  if (preset == "table2") return s;
  if (preset == "table5") {
    s.preset = "table5";
    s.spacecraft.J_kgm2 = Eigen::Vector3d(0.66, 0.66, 1.0).asDiagonal();
    s.spacecraft.hw_Nms = 0.0576;
    s.spacecraft.gimbal_rate_max_rad_s = 4.0;
    s.spacecraft.gimbal_accel_max_rad_s2 = 4.0;
    s.maneuver.axis = Eigen::Vector3d::UnitZ();
    s.maneuver.angle_deg = 30.0;
    return s;
  }
  throw InputError("preset = \"" + preset + "\": unknown preset; expected table2 or table5");
}

namespace {

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ": malformed TOML at line " << e.source().begin.line << ", column " << e.source().begin.column
       << ": " << e.description();
    throw InputError(os.str());
  }
}

// The preset the file names (the defaults when it names none), before its own keys override it.
Scenario base_scenario(const toml::table& root, const std::string& source) {
  Scenario s;
  if (const toml::node* p = root.get("preset")) {
    const std::string preset = as_string(*p, source, "preset");  // names the source itself
    try {
      s = builtin_scenario(preset);
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.what());
    }
  }
  return s;
}

void read_spacecraft(const toml::table& t, const std::string& source, const std::string& full, SpacecraftConfig& c) {
  for_each_key(t, source, full, {"J_kgm2", "hw_Nms", "gimbal_rate_max_rad_s", "gimbal_accel_max_rad_s2", "theta0_deg"},
               [&](const std::string& k, const std::string& f, const toml::node& v) {
                 if (k == "J_kgm2")
                   c.J_kgm2 = as_matrix3(v, source, f);
                 else if (k == "hw_Nms")
                   c.hw_Nms = as_number(v, source, f);
                 else if (k == "gimbal_rate_max_rad_s")
                   c.gimbal_rate_max_rad_s = as_number(v, source, f);
                 else if (k == "gimbal_accel_max_rad_s2")
                   c.gimbal_accel_max_rad_s2 = as_number(v, source, f);
                 else if (k == "theta0_deg")
                   c.theta0_deg = Eigen::Map<const Eigen::Vector4d>(as_numbers(v, source, f, 4).data());
               });
}

void read_array(const toml::table& t, const std::string& source, const std::string& full, ArrayConfig& a) {
  std::set<std::string> given;
  for_each_key(t, source, full, {"kind", "skew_deg", "gimbal_axes", "reference_dirs", "theta0_deg"},
               [&](const std::string& k, const std::string& f, const toml::node& v) {
                 given.insert(k);
                 if (k == "kind")
                   a.kind = as_string(v, source, f);
                 else if (k == "skew_deg")
                   a.skew_deg = as_number(v, source, f);
                 else if (k == "gimbal_axes")
                   a.gimbal_axes = as_vectors3(v, source, f);
                 else if (k == "reference_dirs")
                   a.reference_dirs = as_vectors3(v, source, f);
                 else if (k == "theta0_deg")
                   a.theta0_deg = as_numbers(v, source, f, 0);
               });
  // A key of another kind is a mistake the file should hear about, not a value silently unused.
  for (const std::string& k : given) {
    const bool pyramid_key = k == "skew_deg",
               custom_key = k == "gimbal_axes" || k == "reference_dirs" || k == "theta0_deg";
    if ((pyramid_key && a.kind != "pyramid") || (custom_key && a.kind != "custom"))
      fail(source, full + "." + k,
           std::string("applies to kind = \"") + (pyramid_key ? "pyramid" : "custom") + "\" only; kind is \"" + a.kind +
               "\"");
  }
}

void read_maneuver(const toml::table& t, const std::string& source, const std::string& full, ManeuverConfig& m) {
  for_each_key(t, source, full, {"axis", "angle_deg", "mode"},
               [&](const std::string& k, const std::string& f, const toml::node& v) {
                 if (k == "axis")
                   m.axis = Eigen::Map<const Eigen::Vector3d>(as_numbers(v, source, f, 3).data());
                 else if (k == "angle_deg")
                   m.angle_deg = as_number(v, source, f);
                 else if (k == "mode")
                   m.mode = parse_mode(as_string(v, source, f), source + ": " + f);
               });
}

void read_map(const toml::table& t, const std::string& source, const std::string& full, MapConfig& m) {
  for_each_key(t, source, full, {"grid", "angles_deg"},
               [&](const std::string& k, const std::string& f, const toml::node& v) {
                 if (k == "grid")
                   m.grid = as_string(v, source, f);
                 else if (k == "angles_deg") {
                   m.angles_deg = as_numbers(v, source, f, 0);
                   if (m.angles_deg.empty()) fail(source, f, "must list at least one angle");
                 }
               });
}

void read_control(const toml::table& t, const std::string& source, const std::string& full, ControlConfig& c) {
  for_each_key(
      t, source, full,
      {"kp_Nm", "kd_Nms_rad", "J_actual_offset_kgm2", "epsilon", "reference", "settle_time_s", "singular_threshold"},
      [&](const std::string& k, const std::string& f, const toml::node& v) {
        if (k == "kp_Nm")
          c.kp_Nm = as_number(v, source, f);
        else if (k == "kd_Nms_rad")
          c.kd_Nms_rad = as_number(v, source, f);
        else if (k == "J_actual_offset_kgm2")
          c.J_actual_offset_kgm2 = as_matrix3(v, source, f);
        else if (k == "epsilon")
          c.epsilon = as_number(v, source, f);
        else if (k == "reference")
          c.reference = as_string(v, source, f);
        else if (k == "settle_time_s")
          c.settle_time_s = as_number(v, source, f);
        else if (k == "singular_threshold")
          c.singular_threshold = as_number(v, source, f);
      });
}

}  // namespace

Scenario scenario_from_toml(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  Scenario s = base_scenario(root, source);
  for_each_key(root, source, "", {"preset", "spacecraft", "array", "maneuver", "map", "control"},
               [&](const std::string& key, const std::string& full, const toml::node& node) {
                 if (key == "preset") return;
                 const toml::table& t = as_table(node, source, full);
                 if (key == "spacecraft")
                   read_spacecraft(t, source, full, s.spacecraft);
                 else if (key == "array")
                   read_array(t, source, full, s.array);
                 else if (key == "maneuver")
                   read_maneuver(t, source, full, s.maneuver);
                 else if (key == "map")
                   read_map(t, source, full, s.map);
                 else if (key == "control")
                   read_control(t, source, full, s.control);
               });
  try {
    validate(s);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return s;
}

Scenario scenario_from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("config = \"" + path + "\": cannot open the file");
  std::ostringstream os;
  os << in.rdbuf();
  return scenario_from_toml(os.str(), path);
}

namespace {

template <typename Vec>
toml::array toml_array(const Vec& v) {
  toml::array a;
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

toml::array toml_matrix(const Eigen::Matrix3d& m) {
  toml::array a;
  for (int i = 0; i < 3; ++i) a.push_back(toml_array(Eigen::Vector3d(m.row(i).transpose())));
  return a;
}

toml::table array_table(const ArrayConfig& a) {
  toml::table t{{"kind", a.kind}};
  if (a.kind == "pyramid") t.insert("skew_deg", a.skew_deg);
  if (a.kind == "custom") {
    toml::array g, r;
    for (const Eigen::Vector3d& v : a.gimbal_axes) g.push_back(toml_array(v));
    for (const Eigen::Vector3d& v : a.reference_dirs) r.push_back(toml_array(v));
    t.insert("gimbal_axes", g);
    t.insert("reference_dirs", r);
    t.insert("theta0_deg", toml_array(Eigen::Map<const Eigen::VectorXd>(
                               a.theta0_deg.data(), static_cast<Eigen::Index>(a.theta0_deg.size()))));
  }
  return t;
}

}  // namespace

std::string scenario_to_toml(const Scenario& s) {
  const SpacecraftConfig& c = s.spacecraft;
  toml::table doc{
      {"preset", s.preset},
      {"spacecraft", toml::table{{"J_kgm2", toml_matrix(c.J_kgm2)},
                                 {"hw_Nms", c.hw_Nms},
                                 {"gimbal_rate_max_rad_s", c.gimbal_rate_max_rad_s},
                                 {"gimbal_accel_max_rad_s2", c.gimbal_accel_max_rad_s2},
                                 {"theta0_deg", toml_array(c.theta0_deg)}}},
      {"maneuver", toml::table{{"axis", toml_array(s.maneuver.axis)},
                               {"angle_deg", s.maneuver.angle_deg},
                               {"mode", std::string(to_string(s.maneuver.mode))}}},
      {"map",
       toml::table{{"grid", s.map.grid},
                   {"angles_deg", toml_array(Eigen::Map<const Eigen::VectorXd>(
                                      s.map.angles_deg.data(), static_cast<Eigen::Index>(s.map.angles_deg.size())))}}},
      {"control", toml::table{{"kp_Nm", s.control.kp_Nm},
                              {"kd_Nms_rad", s.control.kd_Nms_rad},
                              {"J_actual_offset_kgm2", toml_matrix(s.control.J_actual_offset_kgm2)},
                              {"epsilon", s.control.epsilon},
                              {"reference", s.control.reference},
                              {"settle_time_s", s.control.settle_time_s},
                              {"singular_threshold", s.control.singular_threshold}}}};
  // The roof, the default, is left out: a roof scenario prints (and hashes, for the history) as before [array].
  if (!s.array.is_roof()) doc.insert("array", array_table(s.array));
  std::ostringstream o;
  o << "# cmgatlas scenario (preset " << s.preset << "). SI units; angles in degrees.\n" << doc << "\n";
  return o.str();
}

void validate_in_range(double value, const ValueRange& range, const std::string& field, const std::string& why) {
  if (!range.contains(value))
    throw InputError(field + " = " + num(value) + ": must be in " + range.text + (why.empty() ? "" : " (" + why + ")"));
}

double gimbal_angle_rad(double angle_deg) { return std::remainder(angle_deg, 360.0) * (std::numbers::pi / 180.0); }

void validate_angle_deg(double angle_deg, const std::string& field) {
  validate_in_range(angle_deg, ranges::kManeuverAngleDeg, field);
}

void validate_rotation_angle_deg(double angle_deg, const std::string& field) {
  validate_in_range(angle_deg, ranges::kRotationAngleDeg, field, "a rotation to plan");
}

void validate_map_angles_deg(const std::vector<double>& angles_deg, const std::string& field) {
  if (angles_deg.empty()) throw InputError(field + " = []: must list at least one angle");
  // The first index that is out of range or repeats an earlier angle: the angles sorted with their indices, the
  // second index of each run of equal angles a repeat.
  size_t first = angles_deg.size();
  for (size_t i = 0; i < angles_deg.size() && first == angles_deg.size(); ++i)
    if (!ranges::kRotationAngleDeg.contains(angles_deg[i])) first = i;
  std::vector<std::pair<double, size_t>> sorted;
  sorted.reserve(angles_deg.size());
  for (size_t i = 0; i < first; ++i) sorted.emplace_back(angles_deg[i], i);
  std::sort(sorted.begin(), sorted.end());
  size_t repeat = angles_deg.size();
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].first == sorted[k - 1].first) repeat = std::min(repeat, sorted[k].second);
  if (repeat < first)
    throw InputError(field + "[" + std::to_string(repeat) + "] = " + num(angles_deg[repeat]) + ": given twice");
  if (first < angles_deg.size())
    validate_rotation_angle_deg(angles_deg[first], field + "[" + std::to_string(first) + "]");
}

void validate_axis(const Eigen::Vector3d& axis, const std::string& field) {
  if (!axis.allFinite() || axis.cwiseAbs().maxCoeff() == 0.0)
    throw InputError(field + " = " + vec(axis) + ": must be a finite non-zero vector");
  const double largest = axis.cwiseAbs().maxCoeff();
  if (largest < 1e-100 || largest > 1e100)
    throw InputError(field + " = " + vec(axis) + ": its largest component must be within [1e-100, 1e100]");
}

namespace {

// The array (see to_cmg_array) and its θ0: h_cmg(θ0) = 0, as a rest-to-rest maneuver needs.
void validate_array_theta0(const Scenario& s) {
  const ArrayConfig& a = s.array;
  const CmgArray array = to_cmg_array(a);
  const std::string field = a.kind == "custom" ? "array.theta0_deg" : "spacecraft.theta0_deg";
  if (a.kind == "custom") {
    if (a.theta0_deg.size() != static_cast<size_t>(array.size()))
      throw InputError(field + ": " + std::to_string(a.theta0_deg.size()) + " angles for " +
                       std::to_string(array.size()) + " CMGs; give one per CMG");
    for (size_t i = 0; i < a.theta0_deg.size(); ++i)
      if (!std::isfinite(a.theta0_deg[i])) throw InputError(field + "[" + std::to_string(i) + "]: must be finite");
  }
  const Eigen::VectorXd theta0 = array_theta0_rad(s);
  // The roof by its own Eq. 7 (the fast path); the others by the array's h_i(θ_i).
  const double h_rel = a.is_roof() ? cmg_momentum(Vector4d(theta0), 1.0).norm() : array.momentum(theta0, 1.0).norm();
  if (h_rel > 1e-6)
    throw InputError(field + " = " + vec(theta0 * (180.0 / std::numbers::pi)) +
                     ": the CMG momentum h_cmg(θ0) must be zero for a rest-to-rest maneuver; it is " + num(h_rel) +
                     " hw");
}

}  // namespace

CmgArray to_cmg_array(const ArrayConfig& a) {
  if (a.is_roof()) return CmgArray::roof();
  if (a.kind == "pyramid") {
    validate_in_range(a.skew_deg, ranges::kSkewDeg, "array.skew_deg",
                      "the angle of each gimbal axis from the pyramid's axis z; below 1 deg the pyramid is degenerate");
    return CmgArray::pyramid(a.skew_deg * (std::numbers::pi / 180.0));
  }
  if (a.kind == "custom") return CmgArray::custom(a.gimbal_axes, a.reference_dirs, "array");
  throw InputError("array.kind = \"" + a.kind + "\": must be \"roof\", \"pyramid\" or \"custom\"");
}

Spacecraft to_spacecraft(const Scenario& s) { return to_spacecraft(s.spacecraft, s.array); }

Spacecraft to_spacecraft(const SpacecraftConfig& config, const ArrayConfig& array_config) {
  Spacecraft sc = to_spacecraft(config);
  if (array_config.is_roof()) return sc;
  CmgArray array = to_cmg_array(array_config);
  if (array.size() != 4)
    throw InputError("array.gimbal_axes: " + std::to_string(array.size()) +
                     " CMGs; maneuvers and optimal solves take arrays of 4 so far");
  if (array_config.kind == "custom")
    for (int i = 0; i < 4; ++i) sc.theta0_rad[i] = gimbal_angle_rad(array_config.theta0_deg[i]);
  sc.array = std::move(array);
  return sc;
}

std::string array_label(const ArrayConfig& a) {
  if (a.kind == "pyramid") return "pyramid " + num(a.skew_deg) + "°";
  if (a.kind == "custom") return "custom (" + std::to_string(a.gimbal_axes.size()) + " CMGs)";
  return a.kind;
}

ArrayConfig parse_array_spec(const std::string& text, const std::string& field) {
  ArrayConfig a;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind == "roof" && colon == std::string::npos) return a;
  if (kind != "pyramid")
    throw InputError(field + " = \"" + text + "\": must be roof, pyramid (skew 54.74 deg) or pyramid:SKEW_DEG");
  a.kind = "pyramid";
  if (colon != std::string::npos) {
    const std::string v = text.substr(colon + 1);
    char* end = nullptr;
    a.skew_deg = std::strtod(v.c_str(), &end);
    if (v.empty() || *end)
      throw InputError(field + " = \"" + text + "\": the skew angle \"" + v + "\" is not a number of degrees");
  }
  try {
    to_cmg_array(a);
  } catch (const InputError& e) {
    throw InputError(field + " = \"" + text + "\": " + e.what());
  }
  return a;
}

std::string array_spec(const ArrayConfig& a) {
  if (a.is_roof()) return "roof";
  if (a.kind == "pyramid") {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), a.skew_deg);
    return "pyramid:" + std::string(buf, r.ptr);
  }
  return "";
}

bool same_array(const ArrayConfig& a, const ArrayConfig& b) {
  if (a.kind != b.kind) return false;
  if (a.kind == "pyramid") return a.skew_deg == b.skew_deg;
  if (a.kind == "custom")
    return a.gimbal_axes == b.gimbal_axes && a.reference_dirs == b.reference_dirs && a.theta0_deg == b.theta0_deg;
  return true;
}

Eigen::VectorXd array_theta0_rad(const Scenario& s) {
  const bool custom = s.array.kind == "custom";
  Eigen::VectorXd theta0(custom ? static_cast<Eigen::Index>(s.array.theta0_deg.size()) : 4);
  for (Eigen::Index i = 0; i < theta0.size(); ++i)
    theta0[i] = gimbal_angle_rad(custom ? s.array.theta0_deg[static_cast<size_t>(i)] : s.spacecraft.theta0_deg[i]);
  return theta0;
}

namespace {

// J: symmetric positive definite, its principal moments within ranges::kInertiaKgm2 and not too unequal.
void validate_inertia(const Eigen::Matrix3d& J, const std::string& field) {
  if (!is_spd(J)) throw InputError(field + " = " + mat(J) + ": must be symmetric positive definite");
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
  for (int i = 0; i < 3; ++i)
    if (!ranges::kInertiaKgm2.contains(moments[i]))
      throw InputError(field + " = " + mat(J) + ": its principal moments " + vec(moments) + " must be in " +
                       ranges::kInertiaKgm2.text + " kg*m^2");
  validate_in_range(moments.maxCoeff() / moments.minCoeff(), ranges::kInertiaAnisotropy,
                    field + " (largest / smallest principal moment)");
}

// hw, the gimbal limits and their ratios: the gimbal ramp θ̇max/θ̈max and the body rates hw/λ(J).
void validate_spacecraft(const SpacecraftConfig& c) {
  validate_inertia(c.J_kgm2, "spacecraft.J_kgm2");
  validate_in_range(c.hw_Nms, ranges::kHwNms, "spacecraft.hw_Nms");
  validate_in_range(c.gimbal_rate_max_rad_s, ranges::kGimbalRateRadS, "spacecraft.gimbal_rate_max_rad_s");
  validate_in_range(c.gimbal_accel_max_rad_s2, ranges::kGimbalAccelRadS2, "spacecraft.gimbal_accel_max_rad_s2");
  validate_in_range(c.gimbal_rate_max_rad_s / c.gimbal_accel_max_rad_s2, ranges::kGimbalRampS,
                    "spacecraft.gimbal_rate_max_rad_s / gimbal_accel_max_rad_s2", "the gimbals' time to full rate [s]");
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.J_kgm2).eigenvalues();
  const double slowest = c.hw_Nms / moments.maxCoeff(), fastest = c.hw_Nms / moments.minCoeff();
  validate_in_range(ranges::kBodyRateRadS.contains(slowest) ? fastest : slowest, ranges::kBodyRateRadS,
                    "spacecraft.hw_Nms / J_kgm2", "hw over each principal moment: the body rate per hw [rad/s]");
  for (int i = 0; i < 4; ++i)
    validate_in_range(c.theta0_deg[i], ranges::kGimbalAngleDeg, "spacecraft.theta0_deg[" + std::to_string(i) + "]");
}

// A custom array's vectors within validate_axis's range (normalising them neither overflows nor underflows) and its
// θ0 within range; the array itself is checked by to_cmg_array.
void validate_custom_array(const ArrayConfig& a) {
  for (size_t i = 0; i < a.gimbal_axes.size(); ++i)
    validate_axis(a.gimbal_axes[i], "array.gimbal_axes[" + std::to_string(i) + "]");
  for (size_t i = 0; i < a.reference_dirs.size(); ++i)
    validate_axis(a.reference_dirs[i], "array.reference_dirs[" + std::to_string(i) + "]");
  for (size_t i = 0; i < a.theta0_deg.size(); ++i)
    validate_in_range(a.theta0_deg[i], ranges::kGimbalAngleDeg, "array.theta0_deg[" + std::to_string(i) + "]");
}

// The gains, the determinant floors and the settle time in range; J_r = J + offset positive definite
// (validate_actual_inertia, for a simulation, compares its principal moments with J's).
void validate_control(const ControlConfig& c, const Eigen::Matrix3d& J) {
  validate_in_range(c.kp_Nm, ranges::kGainKp, "control.kp_Nm");
  validate_in_range(c.kd_Nms_rad, ranges::kGainKd, "control.kd_Nms_rad");
  validate_in_range(c.epsilon, ranges::kDetFloor, "control.epsilon");
  validate_in_range(c.settle_time_s, ranges::kSettleTimeS, "control.settle_time_s");
  validate_in_range(c.singular_threshold, ranges::kDetFloor, "control.singular_threshold");
  if (c.reference != "modified" && c.reference != "approximate")
    throw InputError("control.reference = \"" + c.reference + "\": must be \"modified\" or \"approximate\"");
  const std::string field = "control.J_actual_offset_kgm2";
  const Eigen::Matrix3d J_r = J + c.J_actual_offset_kgm2;
  if (!c.J_actual_offset_kgm2.allFinite() || !is_spd(J_r))
    throw InputError(field + " = " + mat(c.J_actual_offset_kgm2) +
                     ": J + offset (the actual inertia J_r, Eq. 58) must be symmetric positive definite");
}

}  // namespace

void validate_actual_inertia(const Scenario& s) {
  const Eigen::Matrix3d& J = s.spacecraft.J_kgm2;
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
  const Eigen::Vector3d m_r =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J + s.control.J_actual_offset_kgm2).eigenvalues();
  const double low = m_r.minCoeff() / m.minCoeff(), high = m_r.maxCoeff() / m.maxCoeff();
  validate_in_range(ranges::kInertiaErrorFactor.contains(low) ? high : low, ranges::kInertiaErrorFactor,
                    "control.J_actual_offset_kgm2 (principal moments of J + offset over J's)",
                    "the actual spacecraft within a factor of 10 of the nominal one; set the offset for this J");
}

void validate(const Scenario& s) {
  validate_spacecraft(s.spacecraft);
  if (s.array.kind == "custom") validate_custom_array(s.array);
  validate_array_theta0(s);
  validate_axis(s.maneuver.axis, "maneuver.axis");
  validate_angle_deg(s.maneuver.angle_deg, "maneuver.angle_deg");
  validate_direction_set_spec(s.map.grid, "map.grid");
  validate_map_angles_deg(s.map.angles_deg, "map.angles_deg");
  validate_control(s.control, s.spacecraft.J_kgm2);
}

Spacecraft to_spacecraft(const SpacecraftConfig& c) {
  Spacecraft sc;
  sc.J_kgm2 = c.J_kgm2;
  sc.hw_Nms = c.hw_Nms;
  sc.gimbal_rate_max_rad_s = c.gimbal_rate_max_rad_s;
  sc.gimbal_accel_max_rad_s2 = c.gimbal_accel_max_rad_s2;
  for (int i = 0; i < 4; ++i) sc.theta0_rad[i] = gimbal_angle_rad(c.theta0_deg[i]);
  return sc;
}

}  // namespace cmgatlas
