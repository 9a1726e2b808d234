// The only pybind11 file: numpy arrays in (checked), GIL released, whole run in C++.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <mutex>

#include "pedcert/elementary.hpp"
#include "pedcert/kernel.hpp"
#include "pedcert/sym3.hpp"

#ifdef PEDCERT_OPENMP
#include <omp.h>
#endif

namespace py = pybind11;
using namespace pedcert;

namespace {

// Wrap a dict of numpy arrays; `keep` owns contiguous copies while the kernel reads them.
FieldMap to_fields(const py::dict& d, std::vector<py::array>& keep) {
  FieldMap f;
  for (auto item : d) {
    const std::string name = py::str(item.first);
    py::array a = py::array::ensure(item.second);
    if (!a) throw py::value_error("model field '" + name + "' is not an array");
    const char kind = a.dtype().kind();
    FieldView v;
    if (kind == 'f') {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
      v.kind = 'f';
    } else if (kind == 'i' || kind == 'u' || kind == 'b') {
      a = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
      v.kind = 'i';
    } else {
      throw py::value_error("model field '" + name + "' has dtype " + std::string(py::str(a.dtype())) +
                            "; expected float64 or an integer type");
    }
    keep.push_back(a);
    v.data = a.data();
    for (py::ssize_t k = 0; k < a.ndim(); ++k) v.shape.push_back(a.shape(k));
    f[name] = v;
  }
  return f;
}

py::array_t<double> as_array(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  if (!v.empty()) std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

const char* status_name(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::finished: return "finished";
    case Status::unstable: return "unstable";
    default: return "error";
  }
}

py::dict history(const Model& m, const State& s) {
  const Recorder& r = s.rec;
  const py::ssize_t ns = r.nsamples(), nc = py::ssize_t(r.names.size());
  const py::ssize_t nh = py::ssize_t(m.output.history_node.size()), nsen = m.output.nsensor();
  py::dict channels;
  for (py::ssize_t c = 0; c < nc; ++c) {
    py::array_t<double> col(ns);
    auto w = col.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < ns; ++i) w(i) = r.scalars[i * nc + c];
    channels[py::str(r.names[c])] = col;
  }
  py::dict out;
  out["status"] = status_name(s.status);
  out["message"] = s.message;
  out["steps"] = s.step;
  out["end_time"] = s.time;
  out["time"] = as_array(r.time, {ns});
  out["channels"] = channels;
  out["node_x"] = as_array(r.node_x, {ns, nh, 3});
  out["node_v"] = as_array(r.node_v, {ns, nh, 3});
  out["node_a"] = as_array(r.node_a, {ns, nh, 3});
  out["sensor_x"] = as_array(r.sensor_x, {ns, nsen, 3});
  out["sensor_v"] = as_array(r.sensor_v, {ns, nsen, 3});
  out["sensor_a"] = as_array(r.sensor_a, {ns, nsen, 3});
  const py::ssize_t n = m.node.n;
  out["final_node_x"] = as_array(s.node_x, {n, 3});
  out["final_node_v"] = as_array(s.node_vn, {n, 3});
  out["node_mass"] = as_array(s.node_mass, {n});
  out["node_mass_added"] = as_array(s.node_mass_added, {n});
  return out;
}

extern "C" void on_sigint(int) { interrupt_requested.store(true); }

// SIGINT during a run: a C handler sets interrupt_requested, the loop stops before its next step
// and the history so far is returned with status "interrupted" (Python's own handler would only
// run after the whole run, which then was thrown away). Python's handler is restored afterwards.
// Counted, so runs in several threads install it once and restore it when the last one ends.
class SigintGuard {
 public:
  SigintGuard() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (users_++ == 0) {
      interrupt_requested.store(false);
#ifdef _WIN32
      old_ = std::signal(SIGINT, on_sigint);
#else
      struct sigaction sa {};
      sa.sa_handler = on_sigint;
      sigemptyset(&sa.sa_mask);
      sigaction(SIGINT, &sa, &old_);
#endif
    }
  }
  ~SigintGuard() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--users_ == 0) {
#ifdef _WIN32
      std::signal(SIGINT, old_);
#else
      sigaction(SIGINT, &old_, nullptr);
#endif
    }
  }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int users_ = 0;
#ifdef _WIN32
  static inline void (*old_)(int) = SIG_DFL;
#else
  static inline struct sigaction old_ {};
#endif
};

py::dict run_py(const py::dict& fields, const std::string& stop_channel, py::object progress) {
  std::vector<py::array> keep;
  FieldMap f = to_fields(fields, keep);
  Model m;
  State s;
  Progress cb;
  if (!progress.is_none()) {
    cb = [progress](double t, int64_t n) {
      py::gil_scoped_acquire gil;
      py::object r = progress(t, n);
      return r.is_none() || r.cast<bool>();
    };
  }
  bool interrupted = false;
  {
    py::gil_scoped_release nogil;
    m = compile_model(f);
    m.control.stop_channel_name = stop_channel;
    s = make_state(m);
    SigintGuard guard;
    run(m, s, cb);
    interrupted = s.status == Status::error && interrupt_requested.load();
  }
  py::dict out = history(m, s);
  if (interrupted) out["status"] = "interrupted";
  return out;
}

py::dict inspect_py(const py::dict& fields) {
  std::vector<py::array> keep;
  FieldMap f = to_fields(fields, keep);
  Model m = compile_model(f);
  State s = make_state(m);
  double mass = 0.0, added = 0.0;
  for (int64_t i = 0; i < m.node.n; ++i) {
    mass += s.node_mass[i] - s.node_mass_added[i];
    added += s.node_mass_added[i];
  }
  py::dict out;
  out["nodes"] = m.node.n;
  out["node_mass_total"] = mass;  // deformable nodes and point masses, kg
  out["added_mass"] = added;
  out["dt0"] = s.dt;
  out["stable_dt"] = stable_dt(m, s);
  out["channels"] = s.rec.names;
  // Per element at t = 0: the physical stable step (ms, before mass scaling and TSSFAC; inf for null
  // and rigid elements) and the mass scaling added (kg); per node the added mass (kg).
  out["shell_elem_dt"] = as_array(s.shell.elem_dt, {py::ssize_t(s.shell.elem_dt.size())});
  out["shell_mass_added"] = as_array(s.shell.mass_added, {py::ssize_t(s.shell.mass_added.size())});
  out["hexa_elem_dt"] = as_array(s.hexa.elem_dt, {py::ssize_t(s.hexa.elem_dt.size())});
  out["hexa_mass_added"] = as_array(s.hexa.mass_added, {py::ssize_t(s.hexa.mass_added.size())});
  out["node_mass_added"] = as_array(s.node_mass_added, {py::ssize_t(s.node_mass_added.size())});
  return out;
}

py::dict build_info() {
  py::dict d;
#ifdef PEDCERT_OPENMP
  d["openmp"] = true;
  d["max_threads"] = omp_get_max_threads();
#else
  d["openmp"] = false;
  d["max_threads"] = 1;
#endif
  d["compiler"] = std::string(__VERSION__);
#ifdef NDEBUG
  d["build_type"] = "Release";
#else
  d["build_type"] = "Debug";
#endif
  return d;
}

// Test hooks: the kernel's own elementary functions and 3x3 eigen-decomposition on numpy arrays.
py::array_t<double> elementary_py(const std::string& name, py::array_t<double, py::array::c_style | py::array::forcecast> x,
                                  py::object y_obj) {
  py::array_t<double, py::array::c_style | py::array::forcecast> y;
  const bool binary = name == "atan2" || name == "pow";
  if (binary) {
    y = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(y_obj);
    if (!y || y.size() != x.size()) throw py::value_error(name + " needs a second array of the same size");
  }
  py::array_t<double> out(x.size());
  const double* xp = x.data();
  const double* yp = binary ? y.data() : nullptr;
  double* o = out.mutable_data();
  const py::ssize_t n = x.size();
  for (py::ssize_t i = 0; i < n; ++i) {
    if (name == "sin") o[i] = em::sin(xp[i]);
    else if (name == "cos") o[i] = em::cos(xp[i]);
    else if (name == "exp") o[i] = em::exp(xp[i]);
    else if (name == "log") o[i] = em::log(xp[i]);
    else if (name == "atan2") o[i] = em::atan2(xp[i], yp[i]);
    else if (name == "pow") o[i] = em::pow(xp[i], yp[i]);
    else throw py::value_error("unknown elementary function '" + name + "' (sin, cos, exp, log, atan2, pow)");
  }
  return out;
}

py::tuple sym3_eigen_py(py::array_t<double, py::array::c_style | py::array::forcecast> a) {
  if (a.ndim() != 2 || a.shape(1) != 6) throw py::value_error("sym3_eigen needs an (n, 6) array: a00 a11 a22 a01 a12 a20");
  const py::ssize_t n = a.shape(0);
  py::array_t<double> lam({n, py::ssize_t(3)}), vec({n, py::ssize_t(3), py::ssize_t(3)});
  const double* ap = a.data();
  double* lp = lam.mutable_data();
  double* vp = vec.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    double v[3][3];
    sym3_eigen(ap + 6 * i, lp + 3 * i, v);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) vp[9 * i + 3 * r + c] = v[r][c];
  }
  return py::make_tuple(lam, vec);
}

}  // namespace

PYBIND11_MODULE(_core, mod) {
  mod.doc() = "pedcert explicit FE kernel (private; use pedcert.simulate)";
  mod.attr("__version__") = PEDCERT_VERSION;
  mod.def("run", &run_py, py::arg("fields"), py::arg("stop_channel") = "", py::arg("progress") = py::none(),
          "Compile the fields into a Model, run it to the end, return the recorded history.");
  mod.def("inspect", &inspect_py, py::arg("fields"), "Compile the fields and report sizes, mass and the first step.");
  mod.def("build_info", &build_info);
  mod.def("_elementary", &elementary_py, py::arg("name"), py::arg("x"), py::arg("y") = py::none(),
          "Test hook: the kernel's own sin, cos, exp, log, atan2(x, y), pow(x, y) on an array.");
  mod.def("_sym3_eigen", &sym3_eigen_py, py::arg("a"),
          "Test hook: eigenvalues (n, 3) and eigenvector columns (n, 3, 3) of symmetric 3x3 (n, 6).");
}
