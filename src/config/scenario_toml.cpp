// The scenario file: read and written from the field tables of scenario_fields.h. The one file that includes toml++.
#include <algorithm>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <toml++/toml.h>

#include "config/scenario.h"
#include "config/scenario_fields.h"
#include "errors/input_error.h"

namespace cmgatlas {
namespace {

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

const toml::table& as_table(const toml::node& n, const std::string& source, const std::string& key) {
  if (const toml::table* t = n.as_table()) return *t;
  fail(source, key, "expected a table, got " + type_name(n));
}

// One value, by the type of the member it goes to (see FieldMember).
void read_value(const toml::node& n, const std::string& source, const std::string& key, double& out) {
  out = as_number(n, source, key);
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, std::string& out) {
  out = as_string(n, source, key);
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, Mode& out) {
  out = parse_mode(as_string(n, source, key), source + ": " + key);
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, ArrayKind& out) {
  out = parse_array_kind(as_string(n, source, key), source + ": " + key);
}
int as_integer(const toml::node& n, const std::string& source, const std::string& key) {
  if (auto v = n.value<int64_t>(); v && n.is_integer() && *v >= -1000000 && *v <= 1000000) return static_cast<int>(*v);
  fail(source, key, "expected a whole number, got " + type_name(n));
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, int& out) {
  out = as_integer(n, source, key);
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, std::vector<int>& out) {
  const toml::array* arr = n.as_array();
  if (!arr) fail(source, key, "expected an array of whole numbers, got " + type_name(n));
  out.clear();
  for (size_t i = 0; i < arr->size(); ++i)
    out.push_back(as_integer(*arr->get(i), source, key + "[" + std::to_string(i) + "]"));
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, SkewAngles& out) {
  if (n.is_array())
    out.deg = as_numbers(n, source, key, 0);
  else
    out.deg = {as_number(n, source, key)};
  if (out.deg.empty()) fail(source, key, "must list at least one angle");
}
template <int N>
void read_value(const toml::node& n, const std::string& source, const std::string& key,
                Eigen::Matrix<double, N, 1>& out) {
  out = Eigen::Map<const Eigen::Matrix<double, N, 1>>(as_numbers(n, source, key, N).data());
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, std::vector<double>& out) {
  out = as_numbers(n, source, key, 0);
}
void read_value(const toml::node& n, const std::string& source, const std::string& key,
                std::vector<Eigen::Vector3d>& out) {
  out = as_vectors3(n, source, key);
}
void read_value(const toml::node& n, const std::string& source, const std::string& key, Eigen::Matrix3d& out) {
  out = as_matrix3(n, source, key);
}

// The keys of a table, sorted, as the unknown-key message lists them.
std::string key_list(std::vector<std::string> keys) {
  std::sort(keys.begin(), keys.end());
  std::string list;
  for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

// The field of `section` named `key`; an unknown key is an error that lists the known ones.
template <typename Section>
const Field<Section>& find_field(const SectionFields<Section>& section, const std::string& key,
                                 const std::string& source, const std::string& full) {
  for (const Field<Section>& f : section.fields)
    if (key == f.key) return f;
  std::vector<std::string> known;
  for (const Field<Section>& f : section.fields) known.emplace_back(f.key);
  fail(source, full, "unknown key (known here: " + key_list(known) + ")");
}

// Reads the keys of a section's table into `out`, each by its field. An unknown key, or (in [array]) a key of another
// kind than the one the section ends with, is an error: a mistake the file should hear about, not a value unused.
template <typename Section>
void read_section(const toml::table& t, const std::string& source, const SectionFields<Section>& section,
                  Section& out) {
  std::vector<const Field<Section>*> given;
  for (auto&& entry : t) {
    // Not a structured binding: clang 14 refuses one captured by the lambda below (the sanitizer build).
    const toml::node& node = entry.second;
    const std::string key(entry.first.str()), full = section.name + ("." + key);
    const Field<Section>& field = find_field(section, key, source, full);
    std::visit(
        [&](auto member) {
          auto& value = out.*member;
          read_value(node, source, full, value);
          if constexpr (requires { value.empty(); })
            if (field.if_empty && value.empty()) fail(source, full, field.if_empty);
        },
        field.member);
    given.push_back(&field);
  }
  if constexpr (requires { out.kind; })
    for (const Field<Section>* field : given)
      if (!field_applies(*field, out))
        fail(source, section.name + ("." + std::string(field->key)),
             std::string("applies to kind = \"") + field->only_kind + "\" only; kind is \"" +
                 std::string(to_string(out.kind)) + "\"");
}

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

// Reads the top-level key `key`: a section (a table) into `s`; `preset` is read by base_scenario.
void read_top_level_key(const std::string& key, const toml::node& node, const std::string& source, Scenario& s) {
  if (key == "preset") return;
  bool known = false;
  for_each_section([&](const auto& section) {
    if (known || key != section.name) return;
    known = true;
    read_section(as_table(node, source, key), source, section, s.*section.member);
  });
  if (known) return;
  std::vector<std::string> keys = {"preset"};
  for_each_section([&](const auto& section) { keys.emplace_back(section.name); });
  fail(source, key, "unknown key (known here: " + key_list(keys) + ")");
}

// One value as TOML writes it, by the type of its member.
double toml_value(double v) { return v; }
std::string toml_value(const std::string& v) { return v; }
std::string toml_value(Mode mode) { return std::string(to_string(mode)); }
std::string toml_value(ArrayKind kind) { return std::string(to_string(kind)); }
int64_t toml_value(int v) { return v; }
toml::array toml_value(const std::vector<int>& v) {
  toml::array a;
  for (int k : v) a.push_back(static_cast<int64_t>(k));
  return a;
}
template <typename Vec>
toml::array toml_value(const Vec& v) {
  toml::array a;
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
toml::array toml_value(const std::vector<double>& v) {
  return toml_value(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
}
toml::array toml_value(const std::vector<Eigen::Vector3d>& rows) {
  toml::array a;
  for (const Eigen::Vector3d& row : rows) a.push_back(toml_value(row));
  return a;
}
toml::array toml_value(const Eigen::Matrix3d& m) {
  toml::array a;
  for (int i = 0; i < 3; ++i) a.push_back(toml_value(Eigen::Vector3d(m.row(i).transpose())));
  return a;
}

// The section's keys of its kind (field_applies), each as its table gives it.
template <typename Section>
toml::table section_table(const SectionFields<Section>& section, const Section& value) {
  toml::table t;
  const Section defaults{};
  for (const Field<Section>& field : section.fields)
    if (field_applies(field, value))
      std::visit(
          [&](auto member) {
            if (field.omit_default && value.*member == defaults.*member) return;
            if constexpr (std::is_same_v<std::decay_t<decltype(value.*member)>, SkewAngles>) {
              // One angle prints as a number, as before the list form.
              const std::vector<double>& deg = (value.*member).deg;
              if (deg.size() == 1)
                t.insert(field.key, deg[0]);
              else
                t.insert(field.key, toml_value(deg));
            } else {
              t.insert(field.key, toml_value(value.*member));
            }
          },
          field.member);
  return t;
}

}  // namespace

Scenario scenario_from_toml(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  Scenario s = base_scenario(root, source);
  for (auto&& [k, node] : root) read_top_level_key(std::string(k.str()), node, source, s);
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

std::string scenario_to_toml(const Scenario& s) {
  toml::table doc{{"preset", s.preset}};
  for_each_section([&](const auto& section) {
    const auto& value = s.*section.member;
    // The roof, the default, is left out: a roof scenario prints (and hashes, for the history) as before [array].
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, ArrayConfig>)
      if (is_default_array(value)) return;
    doc.insert(section.name, section_table(section, value));
  });
  std::ostringstream o;
  o << "# cmgatlas scenario (preset " << s.preset << "). SI units; angles in degrees.\n" << doc << "\n";
  return o.str();
}

}  // namespace cmgatlas
