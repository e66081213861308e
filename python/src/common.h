#pragma once
// Shared by the binding units: numpy <-> mesh conversion, JSON -> dict, and the Progress adaptor
// that calls a Python callback with the GIL held and turns Ctrl-C into a clean stop.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/core/report.h"

namespace facet::python {

namespace py = pybind11;

/// A mesh as Python sees it: the library's PolyMesh (double precision, polygons kept).
struct Mesh {
  PolyMesh mesh;
};

/// V (n, 3) float64 (taken without a copy when already C-contiguous float64) and faces as an
/// int (m, k) array or a sequence of index sequences. Throws InputError naming the problem.
Mesh mesh_from_arrays(const py::object& V, const py::object& faces);
py::array_t<double> vertices_array(const PolyMesh& mesh);
/// (m, k) int64 array when every face has k corners, else a list of int64 arrays.
py::object faces_object(const PolyMesh& mesh);

/// A JSON value as the equivalent Python object (dict, list, float, ...).
py::object to_python(const json& j);

/// Raises facet.SolverError(message) carrying the attribute `report`: `report` with status
/// "failed" and the reason, as the CLI writes it for a failed run.
[[noreturn]] void raise_solver_error(const std::string& message, json report);

/// Raised through the library when the user pressed Ctrl-C during a call.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

/// Runs `body` with the GIL released, giving it a Progress that calls `callback(stage,
/// fraction)` (if not None) at most every 0.1 s and on every new stage, and that checks for
/// Ctrl-C: on one, it stops the computation and KeyboardInterrupt is raised here.
/// Only the calling thread calls back into Python (never from inside OpenMP regions).
template <class Body>
auto with_progress(const py::object& callback, Body&& body);

class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callback);
  Progress progress();
  bool interrupted() const { return interrupted_.load(); }
  /// Re-raises a Python exception thrown by the callback, or KeyboardInterrupt.
  void raise_pending();

 private:
  void call(const std::string& stage, double fraction, const std::string& detail);
  py::object callback_;
  std::thread::id owner_;
  std::atomic<bool> interrupted_{false};
  std::string last_stage_;
  double last_time_ = -1;
  bool callback_failed_ = false;
  py::object callback_error_type_, callback_error_value_, callback_error_trace_;
};

template <class Body>
auto with_progress(const py::object& callback, Body&& body) {
  ProgressBridge bridge(callback);
  Progress progress = bridge.progress();
  using R = decltype(body(progress));
  std::optional<R> result;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    try {
      result.emplace(body(progress));
    } catch (...) {
      error = std::current_exception();
    }
  }
  bridge.raise_pending();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

/// For the calls with a stop flag of their own (zome approx, zome panel), whose progress comes
/// from inside parallel regions: runs `body(progress, stop)` on a worker thread while the
/// calling thread (GIL released) wakes every 0.1 s to check for Ctrl-C and to call
/// `callback(stage, fraction)` with every new stage and the latest fraction. Ctrl-C, or an
/// exception raised by the callback, sets `stop` (the algorithm ends at its next check; the
/// worker's progress also throws Interrupted outside parallel regions), and that exception or
/// KeyboardInterrupt is raised here once the worker has finished.
template <class Body>
auto with_stop(const py::object& callback, Body&& body);

class StopBridge {
 public:
  explicit StopBridge(py::object callback) : callback_(std::move(callback)) {}
  /// Thread-safe: records the stage; throws Interrupted once stopped (outside OpenMP regions).
  Progress progress();
  /// On the calling thread, GIL released: checks for Ctrl-C and calls the callback.
  void poll();
  /// Re-raises the callback's exception or KeyboardInterrupt, if any.
  void raise_pending();
  std::atomic<bool> stop{false};

 private:
  py::object callback_;
  std::mutex mutex_;
  std::vector<std::pair<std::string, double>> updates_;  // since the last poll: each stage, latest fraction
  py::object error_type_, error_value_, error_trace_;
  bool failed_ = false;
};

template <class Body>
auto with_stop(const py::object& callback, Body&& body) {
  StopBridge bridge(callback);
  Progress progress = bridge.progress();
  using R = decltype(body(progress, bridge.stop));
  std::optional<R> result;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    std::promise<void> done;
    std::future<void> finished = done.get_future();
    std::thread worker([&] {
      try {
        result.emplace(body(progress, bridge.stop));
      } catch (...) {
        error = std::current_exception();
      }
      done.set_value();
    });
    while (finished.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) bridge.poll();
    worker.join();
  }
  bridge.raise_pending();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

void bind_core(py::module_& m);
void bind_planar(py::module_& m);
void bind_spaceframe(py::module_& m);
void bind_pointfold(py::module_& m);
void bind_zome(py::module_& m);

}  // namespace facet::python
