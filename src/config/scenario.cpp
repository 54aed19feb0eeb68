#include "config/scenario.h"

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

void require_positive(double v, const std::string& field) {
  if (!(std::isfinite(v) && v > 0.0)) throw InputError(field + " = " + num(v) + ": must be > 0 and finite");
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

void validate_angle_deg(double angle_deg, const std::string& field) {
  if (!(std::isfinite(angle_deg) && angle_deg >= 0.0 && angle_deg <= 180.0))
    throw InputError(field + " = " + num(angle_deg) + ": must be in [0, 180]");
}

void validate_rotation_angle_deg(double angle_deg, const std::string& field) {
  if (!(std::isfinite(angle_deg) && angle_deg > 0.0 && angle_deg <= 180.0))
    throw InputError(field + " = " + num(angle_deg) + ": must be in (0, 180] (a rotation to plan)");
}

void validate_map_angles_deg(const std::vector<double>& angles_deg, const std::string& field) {
  if (angles_deg.empty()) throw InputError(field + " = []: must list at least one angle");
  for (size_t i = 0; i < angles_deg.size(); ++i) {
    validate_rotation_angle_deg(angles_deg[i], field + "[" + std::to_string(i) + "]");
    for (size_t j = 0; j < i; ++j)
      if (angles_deg[j] == angles_deg[i])
        throw InputError(field + "[" + std::to_string(i) + "] = " + num(angles_deg[i]) + ": given twice");
  }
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
    if (!(std::isfinite(a.skew_deg) && a.skew_deg > 0.0 && a.skew_deg <= 90.0))
      throw InputError("array.skew_deg = " + num(a.skew_deg) +
                       ": must be in (0, 90] (the angle of each gimbal axis from the pyramid's axis z)");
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
    for (int i = 0; i < 4; ++i) sc.theta0_rad[i] = array_config.theta0_deg[i] * (std::numbers::pi / 180.0);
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
  if (s.array.kind == "custom")
    return Eigen::Map<const Eigen::VectorXd>(s.array.theta0_deg.data(),
                                             static_cast<Eigen::Index>(s.array.theta0_deg.size())) *
           (std::numbers::pi / 180.0);
  return s.spacecraft.theta0_deg * (std::numbers::pi / 180.0);
}

void validate(const Scenario& s) {
  const SpacecraftConfig& c = s.spacecraft;
  if (!is_spd(c.J_kgm2))
    throw InputError("spacecraft.J_kgm2 = " + mat(c.J_kgm2) + ": must be symmetric positive definite");
  require_positive(c.hw_Nms, "spacecraft.hw_Nms");
  require_positive(c.gimbal_rate_max_rad_s, "spacecraft.gimbal_rate_max_rad_s");
  require_positive(c.gimbal_accel_max_rad_s2, "spacecraft.gimbal_accel_max_rad_s2");
  if (!c.theta0_deg.allFinite()) throw InputError("spacecraft.theta0_deg = " + vec(c.theta0_deg) + ": must be finite");
  validate_array_theta0(s);
  validate_axis(s.maneuver.axis, "maneuver.axis");
  validate_angle_deg(s.maneuver.angle_deg, "maneuver.angle_deg");
  validate_direction_set_spec(s.map.grid, "map.grid");
  validate_map_angles_deg(s.map.angles_deg, "map.angles_deg");
  for (const auto& [v, name] :
       {std::pair{s.control.kp_Nm, "control.kp_Nm"}, std::pair{s.control.kd_Nms_rad, "control.kd_Nms_rad"}})
    if (!(std::isfinite(v) && v >= 0.0))
      throw InputError(std::string(name) + " = " + num(v) + ": must be >= 0 and finite");
  require_positive(s.control.epsilon, "control.epsilon");
  require_positive(s.control.settle_time_s, "control.settle_time_s");
  require_positive(s.control.singular_threshold, "control.singular_threshold");
  if (s.control.reference != "modified" && s.control.reference != "approximate")
    throw InputError("control.reference = \"" + s.control.reference + "\": must be \"modified\" or \"approximate\"");
  if (!is_spd(c.J_kgm2 + s.control.J_actual_offset_kgm2))
    throw InputError("control.J_actual_offset_kgm2 = " + mat(s.control.J_actual_offset_kgm2) +
                     ": J + offset (the actual inertia J_r, Eq. 58) must be symmetric positive definite");
}

Spacecraft to_spacecraft(const SpacecraftConfig& c) {
  Spacecraft sc;
  sc.J_kgm2 = c.J_kgm2;
  sc.hw_Nms = c.hw_Nms;
  sc.gimbal_rate_max_rad_s = c.gimbal_rate_max_rad_s;
  sc.gimbal_accel_max_rad_s2 = c.gimbal_accel_max_rad_s2;
  sc.theta0_rad = c.theta0_deg * (std::numbers::pi / 180.0);
  return sc;
}

}  // namespace cmgatlas
