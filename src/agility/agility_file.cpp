// The agility file in HDF5 (the C library's high-level H5LT interface) and CSV: this translation unit alone includes
// HDF5.
#include "agility/agility_file.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "errors/input_error.h"
#include "io/atomic_file.h"
#include "io/csv.h"

namespace cmgatlas {

namespace {

constexpr const char* kHdf5Signature = "\x89HDF\r\n\x1a\n";
constexpr const char* kCsvHeaderStart =
    "angle_deg,direction_index,latitude_deg,longitude_deg,axis_x,axis_y,axis_z,"
    "area_weight,T_approx_s";

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The first bytes of a file ("" when it cannot be read).
std::string file_start(const std::string& path, size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<size_t>(in.gcount()));
  return s;
}

// An HDF5 file id closed on scope exit; HDF5's own error printing is off while one is open.
class H5File {
 public:
  explicit H5File(hid_t id) : id_(id) {}
  ~H5File() {
    if (id_ >= 0) H5Fclose(id_);
  }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  hid_t id() const { return id_; }

 private:
  hid_t id_;
};

void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void check(herr_t status, const std::string& what) {
  if (status < 0) throw InputError(what);
}

void write_string(hid_t f, const char* name, const std::string& value, const std::string& path) {
  check(H5LTset_attribute_string(f, "/", name, value.c_str()), path + ": cannot write attribute " + name);
}

// A dataset without HDF5's modification times (H5Pset_obj_track_times), so that the same model gives the same bytes:
// the report's files and its stage cache rely on it.
void write_dataset(hid_t f, const char* name, hid_t type, const void* data, const std::vector<hsize_t>& dims,
                   const std::string& path) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, false);
  const hid_t set = H5Dcreate2(f, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  const herr_t written = set < 0 ? -1 : H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (set >= 0) H5Dclose(set);
  H5Pclose(dcpl);
  H5Sclose(space);
  check(written, path + ": cannot write dataset " + name);
}

void write_doubles(hid_t f, const char* name, const std::vector<double>& v, std::vector<hsize_t> dims,
                   const std::string& path) {
  write_dataset(f, name, H5T_NATIVE_DOUBLE, v.data(), dims, path);
}

void write_ints(hid_t f, const char* name, const std::vector<int>& v, std::vector<hsize_t> dims,
                const std::string& path) {
  write_dataset(f, name, H5T_NATIVE_INT, v.data(), dims, path);
}

void write_hdf5(const AgilityData& m, const std::string& path) {
  quiet_hdf5();
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(fcpl, false);  // the root group's times too
  const H5File file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT));
  H5Pclose(fcpl);
  if (file.id() < 0) throw InputError(path + ": cannot create the HDF5 file");
  const hid_t f = file.id();
  write_string(f, "format", kAgilityFormat, path);
  const int version = kAgilityFormatVersion;
  check(H5LTset_attribute_int(f, "/", "format_version", &version, 1), path + ": cannot write format_version");
  write_string(f, "kind", std::string(to_string(m.kind)), path);
  write_string(f, "grid", "latlong:" + shortest(m.grid_step_deg), path);
  check(H5LTset_attribute_double(f, "/", "grid_step_deg", &m.grid_step_deg, 1), path + ": cannot write grid_step_deg");
  write_string(f, "interpolation_directions",
               "bicubic Catmull-Rom in (latitude_deg, longitude_deg) on the grid, periodic in longitude, continued "
               "over each pole onto the meridian 180 deg away",
               path);
  write_string(f, "interpolation_angles",
               "monotone cubic Hermite (PCHIP, Fritsch-Carlson, as scipy.interpolate.PchipInterpolator) in "
               "u = angle_deg^(1/3), T = 0 at angle 0",
               path);
  write_string(f, "units", "T in s, angles in deg, axes unit vectors in the body frame", path);
  write_string(f, "scenario_toml", m.scenario_toml, path);
  write_string(f, "provenance_json", m.provenance_json, path);
  const hsize_t A = m.angles_deg.size(), D = m.directions.size();
  std::vector<double> dirs;
  for (const Eigen::Vector3d& e : m.directions) dirs.insert(dirs.end(), {e.x(), e.y(), e.z()});
  write_doubles(f, "angles_deg", m.angles_deg, {A}, path);
  write_doubles(f, "directions", dirs, {D, 3}, path);
  write_doubles(f, "latitude_deg", m.latitude_deg, {D}, path);
  write_doubles(f, "longitude_deg", m.longitude_deg, {D}, path);
  write_doubles(f, "area_weights", m.area_weights, {D}, path);
  write_doubles(f, "T_approx_s", m.T_approx_s, {A, D}, path);
  if (!m.T_optimal_s.empty()) {
    write_doubles(f, "T_optimal_s", m.T_optimal_s, {A, D}, path);
    write_ints(f, "optimal_verified", m.optimal_verified, {A, D}, path);
  }
  if (!m.T_eigen_axis_s.empty()) {
    write_doubles(f, "T_eigen_axis_s", m.T_eigen_axis_s, {A, D}, path);
    write_ints(f, "eigen_axis_verified", m.eigen_axis_verified, {A, D}, path);
  }
  check(H5Fflush(f, H5F_SCOPE_GLOBAL), path + ": cannot write the HDF5 file");
}

std::string read_string(hid_t f, const char* name, const std::string& path) {
  if (H5LTfind_attribute(f, name) <= 0) throw InputError(path + ": attribute " + std::string(name) + " is missing");
  hsize_t dims = 0;
  H5T_class_t cls;
  size_t size = 0;
  check(H5LTget_attribute_info(f, "/", name, &dims, &cls, &size), path + ": cannot read attribute " + name);
  if (cls != H5T_STRING) throw InputError(path + ": attribute " + std::string(name) + " must be a string");
  std::string s(size + 1, '\0');
  check(H5LTget_attribute_string(f, "/", name, s.data()), path + ": cannot read attribute " + name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

// A dataset's values with its shape checked: `dims` the sizes it must have.
template <typename T>
std::optional<std::vector<T>> read_dataset(hid_t f, const char* name, const std::vector<hsize_t>& dims,
                                           const std::string& path, bool required) {
  if (H5LTfind_dataset(f, name) <= 0) {
    if (required) throw InputError(path + ": dataset " + std::string(name) + " is missing");
    return std::nullopt;
  }
  int rank = 0;
  check(H5LTget_dataset_ndims(f, name, &rank), path + ": cannot read dataset " + name);
  std::vector<hsize_t> got(static_cast<size_t>(std::max(rank, 1)));
  H5T_class_t cls;
  size_t size = 0;
  check(H5LTget_dataset_info(f, name, got.data(), &cls, &size), path + ": cannot read dataset " + name);
  got.resize(static_cast<size_t>(rank));
  if (got != dims) {
    std::string want, have;
    for (const hsize_t d : dims) want += (want.empty() ? "" : " x ") + std::to_string(d);
    for (const hsize_t d : got) have += (have.empty() ? "" : " x ") + std::to_string(d);
    throw InputError(path + ": dataset " + std::string(name) + " is " + (have.empty() ? "a scalar" : have) +
                     ", expected " + want);
  }
  size_t n = 1;
  for (const hsize_t d : dims) n *= d;
  std::vector<T> v(n);
  if constexpr (std::is_same_v<T, double>)
    check(H5LTread_dataset_double(f, name, v.data()), path + ": cannot read dataset " + name);
  else
    check(H5LTread_dataset_int(f, name, v.data()), path + ": cannot read dataset " + name);
  return v;
}

AgilityData read_hdf5(const std::string& path) {
  quiet_hdf5();
  const H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (file.id() < 0) throw InputError(path + ": cannot open the HDF5 file");
  const hid_t f = file.id();
  if (read_string(f, "format", path) != kAgilityFormat)
    throw InputError(path + ": not an agility model (its format attribute is not \"" + kAgilityFormat + "\")");
  int version = 0;
  check(H5LTget_attribute_int(f, "/", "format_version", &version), path + ": cannot read format_version");
  if (version != kAgilityFormatVersion)
    throw InputError(path + ": format_version " + std::to_string(version) + ", this build reads " +
                     std::to_string(kAgilityFormatVersion));
  AgilityData m;
  m.kind = parse_agility_kind(read_string(f, "kind", path), path + ": kind");
  check(H5LTget_attribute_double(f, "/", "grid_step_deg", &m.grid_step_deg), path + ": cannot read grid_step_deg");
  m.scenario_toml = read_string(f, "scenario_toml", path);
  m.provenance_json = read_string(f, "provenance_json", path);
  hsize_t dims[2] = {0, 0};
  H5T_class_t cls;
  size_t size = 0;
  if (H5LTfind_dataset(f, "angles_deg") <= 0 || H5LTfind_dataset(f, "latitude_deg") <= 0)
    throw InputError(path + ": dataset angles_deg or latitude_deg is missing");
  check(H5LTget_dataset_info(f, "angles_deg", dims, &cls, &size), path + ": cannot read angles_deg");
  const hsize_t A = dims[0];
  check(H5LTget_dataset_info(f, "latitude_deg", dims, &cls, &size), path + ": cannot read latitude_deg");
  const hsize_t D = dims[0];
  m.angles_deg = *read_dataset<double>(f, "angles_deg", {A}, path, true);
  const std::vector<double> dirs = *read_dataset<double>(f, "directions", {D, 3}, path, true);
  for (hsize_t d = 0; d < D; ++d) m.directions.emplace_back(dirs[3 * d], dirs[3 * d + 1], dirs[3 * d + 2]);
  m.latitude_deg = *read_dataset<double>(f, "latitude_deg", {D}, path, true);
  m.longitude_deg = *read_dataset<double>(f, "longitude_deg", {D}, path, true);
  m.area_weights = *read_dataset<double>(f, "area_weights", {D}, path, true);
  m.T_approx_s = *read_dataset<double>(f, "T_approx_s", {A, D}, path, true);
  if (auto t = read_dataset<double>(f, "T_optimal_s", {A, D}, path, false)) {
    m.T_optimal_s = std::move(*t);
    m.optimal_verified = *read_dataset<int>(f, "optimal_verified", {A, D}, path, true);
  }
  if (auto t = read_dataset<double>(f, "T_eigen_axis_s", {A, D}, path, false)) {
    m.T_eigen_axis_s = std::move(*t);
    m.eigen_axis_verified = *read_dataset<int>(f, "eigen_axis_verified", {A, D}, path, true);
  }
  return m;
}

double csv_number(const io::CsvTable& t, size_t row, size_t col) {
  const std::string& s = t.rows[row][col];
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw InputError(t.source + ":" + std::to_string(t.row_lines[row]) + ":" + std::to_string(col + 1) + " (" +
                     t.header[col] + "): \"" + s + "\" is not a finite number");
  return v;
}

AgilityData read_csv(const std::string& path) {
  const io::CsvTable t = io::read_csv_file(path);
  const auto column = [&](const std::string& name) -> std::optional<size_t> {
    for (size_t c = 0; c < t.header.size(); ++c)
      if (t.header[c] == name) return c;
    return std::nullopt;
  };
  std::string header;
  for (const std::string& h : t.header) header += (header.empty() ? "" : ",") + h;
  if (header.rfind(kCsvHeaderStart, 0) != 0)
    throw InputError(path + ":1: not an agility table: the header must start with " + kCsvHeaderStart);
  if (t.rows.empty()) throw InputError(path + ": the table has no rows");
  AgilityData m;
  const std::optional<size_t> opt = column("T_optimal_s"), eig = column("T_eigen_axis_s");
  m.kind = opt ? AgilityKind::kOptimal : AgilityKind::kApproximate;
  // Angle-major rows: the first angle's rows give the directions, a new angle starts when the angle changes.
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const double angle = csv_number(t, r, 0);
    if (m.angles_deg.empty() || angle != m.angles_deg.back()) m.angles_deg.push_back(angle);
    if (m.angles_deg.size() == 1) {
      m.latitude_deg.push_back(csv_number(t, r, 2));
      m.longitude_deg.push_back(csv_number(t, r, 3));
      m.directions.emplace_back(csv_number(t, r, 4), csv_number(t, r, 5), csv_number(t, r, 6));
      m.area_weights.push_back(csv_number(t, r, 7));
    } else if (csv_number(t, r, 1) != static_cast<double>(r % m.directions.size())) {
      throw InputError(path + ":" + std::to_string(t.row_lines[r]) + ": direction_index " + t.rows[r][1] +
                       ", expected " + std::to_string(r % m.directions.size()) + " (rows are angle-major)");
    }
    m.T_approx_s.push_back(csv_number(t, r, 8));
    if (opt) m.T_optimal_s.push_back(csv_number(t, r, *opt)), m.optimal_verified.push_back(csv_number(t, r, *opt + 1));
    if (eig)
      m.T_eigen_axis_s.push_back(csv_number(t, r, *eig)), m.eigen_axis_verified.push_back(csv_number(t, r, *eig + 1));
  }
  if (m.latitude_deg.size() > 1) m.grid_step_deg = m.latitude_deg[1] - m.latitude_deg[0];
  if (t.rows.size() != m.cells())
    throw InputError(path + ": " + std::to_string(t.rows.size()) + " rows, expected " +
                     std::to_string(m.angles_deg.size()) + " angles x " + std::to_string(m.directions.size()) +
                     " directions");
  return m;
}

bool is_agility_file(const std::string& path) {
  const std::string start = file_start(path, 8);
  if (start == kHdf5Signature) {
    try {
      quiet_hdf5();
      const H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
      return file.id() >= 0 && read_string(file.id(), "format", path) == kAgilityFormat;
    } catch (const InputError&) {
      return false;
    }
  }
  return file_start(path, std::string(kCsvHeaderStart).size()) == kCsvHeaderStart;
}

void refuse_foreign(const std::string& path, const std::string& field) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(field + " = " + path + ": is a folder; give a file name");
  if (fs::exists(path, ec) && !is_agility_file(path))
    throw InputError(field + " = " + path + ": exists and is not an agility file; it is left as it is");
}

}  // namespace

std::string agility_csv_path(const std::string& path) {
  std::filesystem::path p(path);
  p.replace_extension(".csv");
  return p.string();
}

std::string agility_csv(const AgilityData& m) {
  std::string out = kCsvHeaderStart;
  if (!m.T_optimal_s.empty()) out += ",T_optimal_s,optimal_verified";
  if (!m.T_eigen_axis_s.empty()) out += ",T_eigen_axis_s,eigen_axis_verified";
  out += "\n";
  const size_t D = m.directions.size();
  for (size_t a = 0; a < m.angles_deg.size(); ++a)
    for (size_t d = 0; d < D; ++d) {
      const size_t c = a * D + d;
      const Eigen::Vector3d& e = m.directions[d];
      out += shortest(m.angles_deg[a]) + "," + std::to_string(d) + "," + shortest(m.latitude_deg[d]) + "," +
             shortest(m.longitude_deg[d]) + "," + shortest(e.x()) + "," + shortest(e.y()) + "," + shortest(e.z()) +
             "," + shortest(m.area_weights[d]) + "," + shortest(m.T_approx_s[c]);
      if (!m.T_optimal_s.empty()) out += "," + shortest(m.T_optimal_s[c]) + "," + std::to_string(m.optimal_verified[c]);
      if (!m.T_eigen_axis_s.empty())
        out += "," + shortest(m.T_eigen_axis_s[c]) + "," + std::to_string(m.eigen_axis_verified[c]);
      out += "\n";
    }
  return out;
}

void write_agility_file(const AgilityData& data, const std::string& path, const std::string& field) {
  const std::string csv_path = agility_csv_path(path);
  if (csv_path == path) throw InputError(field + " = " + path + ": the HDF5 file needs another extension than .csv");
  refuse_foreign(path, field);
  refuse_foreign(csv_path, field + "'s CSV twin");
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    write_hdf5(data, tmp);
  } catch (...) {
    std::filesystem::remove(tmp);
    throw;
  }
  std::filesystem::rename(tmp, path);
  io::write_file_atomically(csv_path, agility_csv(data));
}

AgilityData read_agility_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such agility file");
  AgilityData m = file_start(path, 8) == kHdf5Signature ? read_hdf5(path) : read_csv(path);
  validate(m, path);
  return m;
}

}  // namespace cmgatlas
