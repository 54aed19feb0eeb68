// The Python module of the agility model (issue 35): `cmgatlas.AgilityModel`, so that a planner in Python asks for
// slew times directly, one pair or arrays of them. Quaternions are scalar last (x, y, z, w), as in the trajectory CSV
// and the CLI. Bad input (cmgatlas::InputError) becomes a Python ValueError with the library's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <cmgatlas/version.h>

#include "agility/agility_model.h"
#include "errors/input_error.h"

namespace py = pybind11;

namespace {

using cmgatlas::AgilityModel;
using cmgatlas::Quaternion;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string shape_text(const DoubleArray& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// `value` as a C-contiguous array of doubles (a copy only when it is not one already); ValueError naming `name` for
// what numpy cannot read as numbers.
DoubleArray as_doubles(const py::handle& value, const std::string& name) {
  DoubleArray a = DoubleArray::ensure(value);
  if (!a) throw py::value_error(name + ": must be numbers (a sequence or a numpy array of floats)");
  return a;
}

// A vector of `size` numbers: ValueError naming `name` and the shape for anything else.
DoubleArray as_vector(const py::handle& value, const std::string& name, py::ssize_t size, const char* what) {
  DoubleArray a = as_doubles(value, name);
  if (a.ndim() != 1 || a.shape(0) != size)
    throw py::value_error(name + ": shape " + shape_text(a) + ", expected (" + std::to_string(size) + ",): " + what);
  return a;
}

// A rotation axis for time_for and reach_deg: finite and not zero, made a unit vector here.
Eigen::Vector3d unit_axis(const py::handle& value) {
  const DoubleArray a = as_vector(value, "axis", 3, "a body-frame axis (x, y, z)");
  const Eigen::Vector3d v(a.data()[0], a.data()[1], a.data()[2]);
  if (!v.allFinite() || v.norm() == 0.0)
    throw py::value_error("axis = [" + number_text(v.x()) + ", " + number_text(v.y()) + ", " + number_text(v.z()) +
                          "]: must be a finite, non-zero vector");
  return v.normalized();
}

// Rows of a quaternion argument of slew_time: 1 for a single (4,) quaternion, n for an (n, 4) array.
py::ssize_t quaternion_rows(const DoubleArray& a, const char* name) {
  if (a.ndim() == 1 && a.shape(0) == 4) return 1;
  if (a.ndim() == 2 && a.shape(1) == 4) return a.shape(0);
  throw py::value_error(std::string(name) + ": shape " + shape_text(a) +
                        ", expected (4,) or (n, 4): quaternions (x, y, z, w), scalar last");
}

// The n × 4 values of a quaternion argument: its own buffer, or a single quaternion repeated n times (in `tiled`).
const double* quaternion_rows_of(const DoubleArray& a, py::ssize_t n, std::vector<double>& tiled) {
  if (a.ndim() == 2) return a.data();
  tiled.resize(4 * static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) std::memcpy(tiled.data() + 4 * i, a.data(), 4 * sizeof(double));
  return tiled.data();
}

// slew_time: a float for one pair of (4,) quaternions, else an array of n times (AgilityModel::slew_times, without
// the GIL), a single quaternion on either side paired with every row of the other.
py::object slew_time(const AgilityModel& model, const py::object& q_from, const py::object& q_to) {
  const DoubleArray a = as_doubles(q_from, "q_from"), b = as_doubles(q_to, "q_to");
  const py::ssize_t na = quaternion_rows(a, "q_from"), nb = quaternion_rows(b, "q_to");
  if (a.ndim() == 1 && b.ndim() == 1) return py::float_(model.slew_time(Quaternion(a.data()), Quaternion(b.data())));
  if (a.ndim() == 2 && b.ndim() == 2 && na != nb)
    throw py::value_error("q_from has " + std::to_string(na) + " rows and q_to " + std::to_string(nb) +
                          ": they must match (or one of them be a single quaternion)");
  const py::ssize_t n = a.ndim() == 2 ? na : nb;
  std::vector<double> tiled_a, tiled_b;
  const double* pa = quaternion_rows_of(a, n, tiled_a);
  const double* pb = quaternion_rows_of(b, n, tiled_b);
  py::array_t<double> T_s(n);
  double* out = T_s.mutable_data();
  {
    py::gil_scoped_release release;
    model.slew_times(pa, pb, static_cast<size_t>(n), out);
  }
  return T_s;
}

py::tuple slew(const AgilityModel& model, const py::object& q_from, const py::object& q_to) {
  const char* what = "a quaternion (x, y, z, w), scalar last";
  const DoubleArray a = as_vector(q_from, "q_from", 4, what), b = as_vector(q_to, "q_to", 4, what);
  const cmgatlas::SlewAnswer s = model.slew(Quaternion(a.data()), Quaternion(b.data()));
  py::array_t<double> axis(3);
  for (int i = 0; i < 3; ++i) axis.mutable_data()[i] = s.axis[i];
  return py::make_tuple(s.T_s, axis, s.angle_deg);
}

std::string repr(const AgilityModel& model) {
  const cmgatlas::AgilityData& d = model.data();
  return "<cmgatlas.AgilityModel kind=" + std::string(cmgatlas::to_string(d.kind)) +
         ", grid latlong:" + number_text(d.grid_step_deg) + " (" + std::to_string(d.directions.size()) +
         " directions), " + std::to_string(d.angles_deg.size()) + " angles up to " +
         number_text(model.max_angle_deg()) + " deg>";
}

constexpr const char* kModelDoc = R"doc(An agility model: the minimum rest-to-rest slew time between two attitudes.

Read from an agility file written by ``cmgatlas agility`` (HDF5, or its CSV twin). The time depends only on the
rotation between the two attitudes in the body frame of the first, its axis and angle, interpolated from the file's
table: across directions bicubically on the sphere, across angles monotonically.

Quaternions are scalar last, (x, y, z, w), as in cmgatlas's trajectory CSV; each is normalised, and one that is not
finite or has a norm outside [0.5, 2] raises ValueError naming it. Times are in seconds, angles in degrees.
)doc";

void bind_queries(py::class_<AgilityModel>& cls) {
  cls.def("slew_time", &slew_time, py::arg("q_from"), py::arg("q_to"),
          R"doc(Minimum slew time [s] from attitude q_from to q_to.

Two quaternions (sequences of 4: x, y, z, w) give a float. Arrays of shape (n, 4) give a numpy array of n times,
computed in C++ without the GIL; a single quaternion on one side is paired with every row of the other. A bad row
raises ValueError naming its 0-based index ("pair 12: ...").)doc");
  cls.def("slew", &slew, py::arg("q_from"), py::arg("q_to"),
          R"doc(One slew: (T_s, axis, angle_deg).

T_s [s] is the minimum time, axis the unit rotation axis in the body frame of q_from (a numpy array of 3; zeros for
no rotation), angle_deg [deg] the rotation angle in [0, 180], the short way.)doc");
  cls.def(
      "time_for",
      [](const AgilityModel& m, const py::object& axis, double angle_deg) {
        return m.time_for(unit_axis(axis), angle_deg);
      },
      py::arg("axis"), py::arg("angle_deg"),
      R"doc(Minimum time [s] of a rotation by angle_deg [deg] about axis (body frame, x, y, z; normalised here).

Raises ValueError for an angle outside [0, max_angle_deg] or a zero axis.)doc");
  cls.def(
      "reach_deg",
      [](const AgilityModel& m, const py::object& axis, double T_s) { return m.reach_deg(unit_axis(axis), T_s); },
      py::arg("axis"), py::arg("T_s"),
      R"doc(The agility envelope along axis: the largest angle [deg] such that every rotation about axis by at most that
angle takes at most T_s [s]; max_angle_deg when every angle of the table does.)doc");
}

void bind_properties(py::class_<AgilityModel>& cls) {
  cls.def_property_readonly(
      "kind", [](const AgilityModel& m) { return std::string(cmgatlas::to_string(m.kind())); },
      "Which table slew times come from: \"approx\" (the approximate estimate) or \"optimal\" (time-optimal solves "
      "with the final gimbals back at theta0).");
  cls.def_property_readonly("max_angle_deg", &AgilityModel::max_angle_deg,
                            "The largest angle [deg] of the table (time_for accepts angles in [0, max_angle_deg]).");
  cls.def_property_readonly(
      "grid_step_deg", [](const AgilityModel& m) { return m.data().grid_step_deg; },
      "The step [deg] of the table's latitude-longitude grid of axes (latlong:STEP).");
  cls.def_property_readonly(
      "angles_deg",
      [](const AgilityModel& m) {
        const std::vector<double>& a = m.data().angles_deg;
        return py::array_t<double>(static_cast<py::ssize_t>(a.size()), a.data());
      },
      "The table's angles [deg], ascending from 0 (a numpy array, a copy).");
  cls.def_property_readonly(
      "scenario_toml", [](const AgilityModel& m) { return m.data().scenario_toml; },
      "The scenario the table was computed for, as TOML that `cmgatlas --config` reads (empty from a CSV twin).");
  cls.def_property_readonly(
      "provenance_json", [](const AgilityModel& m) { return m.data().provenance_json; },
      "What computed the table (version, options), as JSON text (empty from a CSV twin).");
  cls.def("__repr__", &repr, "The kind, the grid and the angles of the table.");
}

}  // namespace

PYBIND11_MODULE(cmgatlas, m) {
  m.doc() = R"doc(cmgatlas's agility model for mission planners: minimum slew times between attitudes, from a file.

    import cmgatlas, numpy as np
    model = cmgatlas.AgilityModel("agility.h5")      # written by `cmgatlas agility --out agility.h5`
    model.slew_time([0, 0, 0, 1], [0, 0, 0.3826834, 0.9238795])   # float, seconds
    model.slew_time(q_from, q_to)                   # (n, 4) arrays, scalar last -> n times

Bad input raises ValueError with the library's message.)doc";
  m.attr("__version__") = cmgatlas::kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cmgatlas::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<AgilityModel> cls(m, "AgilityModel", kModelDoc);
  cls.def(py::init([](const std::filesystem::path& path) {
            py::gil_scoped_release release;
            return AgilityModel::load(path.string());
          }),
          py::arg("path"),
          "Reads the agility file at path (HDF5, or its CSV twin); ValueError naming the file for a missing file or "
          "one that is not an agility model.");
  bind_queries(cls);
  bind_properties(cls);
}
