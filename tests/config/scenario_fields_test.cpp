#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <doctest/doctest.h>

#include "config/scenario.h"
#include "config/scenario_fields.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

// Two scenarios in which every key differs from its preset's value: one with a pyramid array, one with a custom one.
const char* const kPyramidToml = R"(preset = "table5"
[spacecraft]
J_kgm2 = [[2, 0.1, 0], [0.1, 3, 0], [0, 0, 4]]
hw_Nms = 0.1
gimbal_rate_max_rad_s = 2
gimbal_accel_max_rad_s2 = 3
theta0_deg = [10, 0, 180, -10, 0, 180]
[array]
kind = "pyramid"
count = 6
skew_deg = 70
failed = [1, 4]
[maneuver]
axis = [1, 2, 3]
angle_deg = 45.5
mode = "exact"
[map]
grid = "fibonacci:100"
angles_deg = [1, 2.5, 179.99]
[control]
kp_Nm = 2
kd_Nms_rad = 3
J_actual_offset_kgm2 = [[0.1, 0, 0], [0, 0.2, 0], [0, 0, 0.3]]
epsilon = 0.01
reference = "approximate"
settle_time_s = 12.5
singular_threshold = 0.02
)";

const char* const kCustomToml = R"(preset = "table2"
[spacecraft]
J_kgm2 = [[1.25, 0, 0], [0, 1.5, 0], [0, 0, 1.75]]
hw_Nms = 0.03
gimbal_rate_max_rad_s = 0.5
gimbal_accel_max_rad_s2 = 1.5
theta0_deg = [10, -10, 10, -10]
[array]
kind = "custom"
gimbal_axes = [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1]]
reference_dirs = [[0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, 1], [1, 0, 0]]
theta0_deg = [0, 0, 0, 180, 0]
failed = [5]
[maneuver]
axis = [0.5, 0.25, 1e-3]
angle_deg = 0
mode = "exact"
[map]
grid = "icosphere:2"
angles_deg = [90, 3]
[control]
kp_Nm = 0.5
kd_Nms_rad = 0.25
J_actual_offset_kgm2 = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]
epsilon = 1e-9
reference = "approximate"
settle_time_s = 0
singular_threshold = 100
)";

template <typename Section>
bool same_value(const Field<Section>& field, const Section& a, const Section& b) {
  return std::visit([&](auto member) { return a.*member == b.*member; }, field.member);
}

// The keys a TOML text sets, as "section.key" ("key" at the top level). Continuation lines of a long array are
// indented; section headers are not.
std::set<std::string> keys_of(const std::string& toml) {
  std::set<std::string> keys;
  std::istringstream in(toml);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == ' ' || line[0] == ']') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const std::string key = line.substr(0, line.find(" = "));
    keys.insert(section.empty() ? key : section + "." + key);
  }
  return keys;
}

// The line "key = value" of [section] in a TOML text that writes one key a line, or "".
std::string line_of(const std::string& toml, const std::string& section, const std::string& key) {
  std::istringstream in(toml);
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.starts_with("[")) current = line.substr(1, line.find(']') - 1);
    if (current == section && line.starts_with(key + " = ")) return line;
  }
  return "";
}

std::string error_of(const std::string& toml) {
  return test::input_error_of([&] { scenario_from_toml(toml, "test.toml"); });
}

// The keys that the unknown-key message of [section] lists.
std::set<std::string> known_keys(const std::string& section) {
  const std::string e = error_of("[" + section + "]\nno_such_key = 1\n");
  const std::string head = "test.toml: " + section + ".no_such_key: unknown key (known here: ";
  REQUIRE(e.starts_with(head));
  REQUIRE(e.ends_with(")"));
  std::set<std::string> keys;
  std::istringstream list(e.substr(head.size(), e.size() - head.size() - 1));
  for (std::string key; std::getline(list >> std::ws, key, ',');) keys.insert(key);
  return keys;
}

}  // namespace

TEST_CASE("The test's scenarios set every member: each read as the text gives it") {
  const Scenario p = scenario_from_toml(kPyramidToml, "pyramid.toml");
  CHECK(p.preset == "table5");
  CHECK(p.spacecraft.J_kgm2 == (Eigen::Matrix3d() << 2, 0.1, 0, 0.1, 3, 0, 0, 0, 4).finished());
  CHECK(p.spacecraft.hw_Nms == 0.1);
  CHECK(p.spacecraft.gimbal_rate_max_rad_s == 2.0);
  CHECK(p.spacecraft.gimbal_accel_max_rad_s2 == 3.0);
  CHECK(p.spacecraft.theta0_deg == std::vector<double>{10, 0, 180, -10, 0, 180});
  CHECK(p.array.kind == ArrayKind::kPyramid);
  CHECK(p.array.count == 6);
  CHECK(p.array.skew_deg.deg == std::vector<double>{70.0});
  CHECK(p.array.failed == std::vector<int>{1, 4});
  CHECK(p.maneuver.axis == Eigen::Vector3d(1, 2, 3));
  CHECK(p.maneuver.angle_deg == 45.5);
  CHECK(p.maneuver.mode == Mode::kExact);
  CHECK(p.map.grid == "fibonacci:100");
  CHECK(p.map.angles_deg == std::vector<double>{1, 2.5, 179.99});
  CHECK(p.control.kp_Nm == 2.0);
  CHECK(p.control.kd_Nms_rad == 3.0);
  CHECK(p.control.J_actual_offset_kgm2 == Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal().toDenseMatrix());
  CHECK(p.control.epsilon == 0.01);
  CHECK(p.control.reference == "approximate");
  CHECK(p.control.settle_time_s == 12.5);
  CHECK(p.control.singular_threshold == 0.02);
  const Scenario c = scenario_from_toml(kCustomToml, "custom.toml");
  CHECK(c.array.kind == ArrayKind::kCustom);
  CHECK(c.array.gimbal_axes == std::vector<Eigen::Vector3d>{{1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 0, 1}});
  CHECK(c.array.reference_dirs == std::vector<Eigen::Vector3d>{{0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}});
  CHECK(c.array.theta0_deg == std::vector<double>{0, 0, 0, 180, 0});
  CHECK(c.array.failed == std::vector<int>{5});
}

TEST_CASE("Every field: the writer writes it, the reader reads it back to the same value, and it is a known key") {
  for (const char* text : {kPyramidToml, kCustomToml}) {
    const Scenario s = scenario_from_toml(text, "test.toml");
    const Scenario preset = builtin_scenario(s.preset);
    const std::string written = scenario_to_toml(s);
    CAPTURE(written);
    const Scenario r = scenario_from_toml(written, "written.toml");
    std::set<std::string> expected_keys = {"preset"};
    for_each_section([&](const auto& section) {
      const auto &value = s.*section.member, &read_back = r.*section.member, &base = preset.*section.member;
      for (const auto& field : section.fields) {
        if (!field_applies(field, value)) continue;
        const std::string name = section.name + ("." + std::string(field.key));
        CAPTURE(name);
        CHECK_FALSE(same_value(field, value, base));  // the scenario sets it, so a writer or reader without it fails
        CHECK(same_value(field, value, read_back));
        expected_keys.insert(name);
        CHECK(known_keys(section.name).count(field.key) == 1);
      }
    });
    CHECK(keys_of(written) == expected_keys);
  }
}

TEST_CASE("Each key alone is read into its own member and changes no other") {
  const Scenario full = scenario_from_toml(kPyramidToml, "test.toml");
  const Scenario preset = builtin_scenario(full.preset);
  const std::string written = scenario_to_toml(full);
  for_each_section([&](const auto& section) {
    if (std::string(section.name) == "array") return;  // its keys go with its kind: the test above reads them
    for (const auto& field : section.fields) {
      // θ0 goes with the array too (one angle per CMG of the pyramid's 6): the test above reads it.
      if (std::string(section.name) == "spacecraft" && std::string(field.key) == "theta0_deg") continue;
      const std::string line = line_of(written, section.name, field.key);
      CAPTURE(line);
      REQUIRE(line != "");
      const Scenario one = scenario_from_toml(
          "preset = \"" + full.preset + "\"\n[" + std::string(section.name) + "]\n" + line + "\n", "one.toml");
      CHECK(same_value(field, one.*section.member, full.*section.member));
      for_each_section([&](const auto& other) {
        for (const auto& f : other.fields) {
          if (&f == static_cast<const void*>(&field)) continue;
          CAPTURE(f.key);
          CHECK(same_value(f, one.*other.member, preset.*other.member));
        }
      });
    }
  });
}

namespace {

// The first number a member holds (a scalar, or a list's first), or nullptr.
template <typename T>
double* first_number(T& v) {
  if constexpr (std::is_same_v<T, double>)
    return &v;
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return v.empty() ? nullptr : &v[0];
  else if constexpr (std::is_same_v<T, SkewAngles>)
    return &v.deg[0];
  else if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector4d>)
    return &v[0];
  else
    return nullptr;
}

template <typename Section>
bool is_scalar(const Field<Section>& field) {
  return std::holds_alternative<double Section::*>(field.member) ||
         std::holds_alternative<int Section::*>(field.member) ||
         std::holds_alternative<SkewAngles Section::*>(field.member);
}

// validate()'s message with the field's first number set to v, in a scenario of the field's kind.
template <typename Section>
std::string error_with(const SectionFields<Section>& section, const Field<Section>& field, double v) {
  Scenario s = builtin_scenario("table2");
  if (field.only_kind)
    s = scenario_from_toml(std::string(field.only_kind) == "pyramid" ? kPyramidToml : kCustomToml, "base.toml");
  std::visit(
      [&](auto member) {
        auto& value = s.*section.member.*member;
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, int>)  // a whole number: the next one out
          value = static_cast<int>(v > field.range->max ? std::ceil(v) : std::floor(v));
        else if (double* number = first_number(value))
          *number = v;
      },
      field.member);
  return test::input_error_of([&] { validate(s); });
}

}  // namespace

TEST_CASE("Every field with a range: validate() refuses the values just outside it and names the key and the range") {
  int checked = 0;
  for_each_section([&](const auto& section) {
    for (const auto& field : section.fields) {
      if (!field.range) continue;
      const std::string name = section.name + ("." + std::string(field.key)) + (is_scalar(field) ? "" : "[0]");
      const std::string refusal = ": must be in " + std::string(field.range->text);
      const auto refuses = [&](const std::string& e) {
        return e.starts_with(name + " = ") && e.find(refusal) != e.npos;
      };
      CAPTURE(name);
      for (double v : {std::nextafter(field.range->min, -INFINITY), std::nextafter(field.range->max, INFINITY)}) {
        CAPTURE(v);
        CHECK(refuses(error_with(section, field, v)));
      }
      for (double v : {field.range->min, field.range->max}) {  // the edges pass this key's rule (another may refuse)
        CAPTURE(v);
        CHECK_FALSE(refuses(error_with(section, field, v)));
      }
      ++checked;
    }
  });
  CHECK(checked >= 13);  // the ranged keys of today: a table that loses a range fails here
}

namespace {

// docs/ranges.md's unit column in the [unit] vocabulary: N·m·s as N*m*s, rad/s² as rad/s^2, – as -.
std::string vocabulary_unit(std::string unit) {
  for (const auto& [from, to] : {std::pair{"·", "*"}, std::pair{"²", "^2"}, std::pair{"–", "-"}})
    for (size_t at; (at = unit.find(from)) != std::string::npos;) unit.replace(at, std::string(from).size(), to);
  return unit;
}

}  // namespace

TEST_CASE("docs/ranges.md gives every ranged key its unit and range, and names no key the tables do not have") {
  const std::string doc = test::read_text(CMGATLAS_SOURCE_DIR "/docs/ranges.md");
  std::set<std::string> known;
  for_each_section([&](const auto& section) {
    for (const auto& field : section.fields) {
      const std::string name = section.name + ("." + std::string(field.key));
      known.insert(name);
      if (!field.range) continue;
      CAPTURE(name);
      // The table row whose first column names the key: | keys | unit | range | why | tests |
      std::istringstream in(doc);
      std::string line, unit, range;
      while (std::getline(in, line) && range.empty()) {
        if (!line.starts_with("| ") || line.find(" | ") == std::string::npos) continue;
        std::vector<std::string> cells;
        for (size_t from = 2, to; (to = line.find(" | ", from)) != std::string::npos; from = to + 3)
          cells.push_back(line.substr(from, to - from));
        if (cells.size() >= 3 && cells[0].find("`" + name + "`") != std::string::npos) {
          unit = vocabulary_unit(cells[1]);
          range = cells[2];
        }
      }
      CHECK(range == field.range->text);
      CHECK(unit == field.unit);
    }
  });
  // Every `section.key` the page names is a key of the tables.
  for (size_t at = 0; (at = doc.find('`', at)) != std::string::npos;) {
    const size_t end = doc.find('`', at + 1);
    if (end == std::string::npos) break;
    const std::string token = doc.substr(at + 1, end - at - 1);
    at = end + 1;
    const size_t dot = token.find('.');
    if (dot == std::string::npos || token.find_first_of(" /") != std::string::npos) continue;
    bool is_section = false;
    for_each_section([&](const auto& section) { is_section |= token.substr(0, dot) == section.name; });
    CAPTURE(token);
    if (is_section) CHECK(known.count(token) == 1);
  }
}
