#include "common.h"

#include <omp.h>

#include <chrono>

#include "facet/core/errors.h"

namespace facet::python {

Mesh mesh_from_arrays(const py::object& V, const py::object& faces) {
  auto points = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(V);
  if (!points || points.ndim() != 2 || points.shape(1) != 3)
    throw InputError("Mesh: V must be a float array of shape (n, 3)");
  PolygonSoup soup;
  const auto p = points.unchecked<2>();
  soup.points.reserve(static_cast<std::size_t>(p.shape(0)));
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    const Vec3 v(p(i, 0), p(i, 1), p(i, 2));
    if (!v.allFinite()) throw InputError("Mesh: V[" + std::to_string(i) + "] is not finite");
    soup.points.push_back(v);
  }
  const long n = static_cast<long>(soup.points.size());
  auto add_face = [&](std::vector<int> f, std::size_t index) {
    if (f.size() < 3) throw InputError("Mesh: face " + std::to_string(index) + " has fewer than 3 corners");
    for (int id : f)
      if (id < 0 || id >= n)
        throw InputError("Mesh: face " + std::to_string(index) + " has vertex index " +
                         std::to_string(id) + " out of range [0, " + std::to_string(n) + ")");
    soup.faces.push_back(std::move(f));
  };
  if (py::isinstance<py::array>(faces) && py::array(faces).ndim() == 2) {
    auto f = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces);
    if (!f) throw InputError("Mesh: faces must be an integer array of shape (m, k)");
    const auto a = f.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      std::vector<int> face;
      for (py::ssize_t k = 0; k < a.shape(1); ++k) face.push_back(static_cast<int>(a(i, k)));
      add_face(std::move(face), static_cast<std::size_t>(i));
    }
  } else {
    std::size_t index = 0;
    for (const py::handle item : faces) {
      std::vector<int> face;
      for (const py::handle id : item) face.push_back(py::cast<int>(id));
      add_face(std::move(face), index++);
    }
  }
  if (soup.faces.empty()) throw InputError("Mesh: no faces");
  return Mesh{build_polymesh(soup, "Mesh")};
}

py::array_t<double> vertices_array(const PolyMesh& mesh) {
  py::array_t<double> out({static_cast<py::ssize_t>(mesh.n_vertices()), py::ssize_t(3)});
  auto a = out.mutable_unchecked<2>();
  for (auto v : mesh.vertices()) {
    const auto& q = mesh.point(v);
    for (int k = 0; k < 3; ++k) a(v.idx(), k) = q[k];
  }
  return out;
}

py::object faces_object(const PolyMesh& mesh) {
  std::size_t degree = 0;
  bool uniform = true;
  for (auto f : mesh.faces()) {
    const std::size_t k = mesh.valence(f);
    if (degree == 0) degree = k;
    uniform = uniform && k == degree;
  }
  if (uniform && degree > 0) {
    py::array_t<long long> out({static_cast<py::ssize_t>(mesh.n_faces()), static_cast<py::ssize_t>(degree)});
    auto a = out.mutable_unchecked<2>();
    for (auto f : mesh.faces()) {
      py::ssize_t k = 0;
      for (auto v : mesh.fv_range(f)) a(f.idx(), k++) = v.idx();
    }
    return out;
  }
  py::list out;
  for (auto f : mesh.faces()) {
    const auto ids = face_vertex_ids(mesh, f);
    py::array_t<long long> face(static_cast<py::ssize_t>(ids.size()));
    auto a = face.mutable_unchecked<1>();
    for (std::size_t k = 0; k < ids.size(); ++k) a(static_cast<py::ssize_t>(k)) = ids[k];
    out.append(face);
  }
  return out;
}

py::object to_python(const json& j) {
  // Looked up per call: a static py::object would be released after the interpreter is gone.
  return py::module_::import("json").attr("loads")(j.dump());
}

void raise_solver_error(const std::string& message, json report) {
  report["status"] = "failed";
  report["reason"] = message;
  py::object type = py::module_::import("facet._facet").attr("SolverError");
  py::object error = type(message);
  error.attr("report") = to_python(report);
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

ProgressBridge::ProgressBridge(py::object callback)
    : callback_(std::move(callback)), owner_(std::this_thread::get_id()) {}

Progress ProgressBridge::progress() {
  return Progress([this](const std::string& stage, double fraction, const std::string& detail) {
    call(stage, fraction, detail);
  });
}

void ProgressBridge::call(const std::string& stage, double fraction, const std::string& detail) {
  // Python only from the thread that made the call, outside parallel regions.
  if (std::this_thread::get_id() != owner_ || omp_in_parallel()) return;
  if (interrupted_) throw Interrupted();
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const bool new_stage = stage != last_stage_;
  if (!new_stage && now - last_time_ < 0.1) return;
  last_stage_ = stage;
  last_time_ = now;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    PyErr_Clear();
    interrupted_ = true;
    throw Interrupted();
  }
  if (callback_.is_none() || callback_failed_) return;
  try {
    callback_(stage, fraction);
  } catch (py::error_already_set& e) {
    // Keep the Python error for raise_pending(); stop the computation like Ctrl-C does.
    callback_failed_ = true;
    callback_error_type_ = e.type();
    callback_error_value_ = e.value();
    callback_error_trace_ = e.trace();
    interrupted_ = true;
    throw Interrupted();
  }
  (void)detail;
}

void ProgressBridge::raise_pending() {
  if (callback_failed_) {
    PyErr_Restore(callback_error_type_.release().ptr(), callback_error_value_.release().ptr(),
                  callback_error_trace_.release().ptr());
    throw py::error_already_set();
  }
  if (interrupted_) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
}

Progress StopBridge::progress() {
  return Progress([this](const std::string& stage, double fraction, const std::string&) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (updates_.empty() || updates_.back().first != stage) {
        updates_.emplace_back(stage, fraction);
      } else {
        updates_.back().second = fraction;
      }
    }
    // Never throw through an OpenMP region (even a one-thread one): only at level 0.
    if (stop.load() && omp_get_level() == 0) throw Interrupted();
  });
}

void StopBridge::poll() {
  std::vector<std::pair<std::string, double>> updates;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    updates.swap(updates_);
  }
  if (stop.load()) return;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    // Keep what the signal handler raised (KeyboardInterrupt for Ctrl-C) for raise_pending().
    py::error_already_set e;
    failed_ = true;
    error_type_ = e.type();
    error_value_ = e.value();
    error_trace_ = e.trace();
    stop = true;
    return;
  }
  if (callback_.is_none()) return;
  try {
    for (const auto& [stage, fraction] : updates) callback_(stage, fraction);
  } catch (py::error_already_set& e) {
    failed_ = true;
    error_type_ = e.type();
    error_value_ = e.value();
    error_trace_ = e.trace();
    stop = true;
  }
}

void StopBridge::raise_pending() {
  if (failed_) {
    PyErr_Restore(error_type_.release().ptr(), error_value_.release().ptr(), error_trace_.release().ptr());
    throw py::error_already_set();
  }
}

}  // namespace facet::python
