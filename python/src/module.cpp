// The extension module facet._facet: core types and functions, the exception classes, and the
// modules' entry functions (bound in the other units). The package facet/__init__.py re-exports
// them with their documentation.
#include "common.h"

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/stats.h"

namespace facet::python {

void bind_core(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", R"doc(A polygon mesh (double precision; faces of any degree, kept as given).

Mesh(V, faces): V is a float (n, 3) array; faces an int (m, k) array or a list of index lists.
Connectivity must be a manifold with consistent orientation (as for every facet command);
otherwise InputError says which faces were rejected.)doc")
      .def(py::init([](const py::object& V, const py::object& faces) { return mesh_from_arrays(V, faces); }),
           py::arg("V"), py::arg("faces"))
      .def_property_readonly("V", [](const Mesh& self) { return vertices_array(self.mesh); },
                             "Vertex coordinates, a new float64 (n, 3) array.")
      .def_property_readonly("faces", [](const Mesh& self) { return faces_object(self.mesh); },
                             "Faces: an int64 (m, k) array if every face has k corners, else a list of int64 arrays.")
      .def_property_readonly("n_vertices", [](const Mesh& self) { return self.mesh.n_vertices(); })
      .def_property_readonly("n_faces", [](const Mesh& self) { return self.mesh.n_faces(); })
      .def("info", [](const Mesh& self) { return to_python(mesh_info_json(self.mesh)); },
           "The statistics of `facet info --json` as a dict (counts, face degrees, boundary loops, genus, ...).")
      .def("__repr__", [](const Mesh& self) {
        return "<facet.Mesh " + std::to_string(self.mesh.n_vertices()) + " vertices, " +
               std::to_string(self.mesh.n_faces()) + " faces>";
      });

  m.def("read", [](const std::string& path) {
        py::gil_scoped_release release;
        return Mesh{read_mesh(path)};
      }, py::arg("path"),
      "Reads an OBJ, OFF, PLY or STL file (as every facet command does: full validation, unused vertices dropped).");
  m.def("write", [](const std::string& path, const Mesh& mesh, bool binary) {
        WriteOptions o;
        o.binary = binary;
        py::gil_scoped_release release;
        write_mesh(path, mesh.mesh, o);
      }, py::arg("path"), py::arg("mesh"), py::arg("binary") = false,
      "Writes OBJ/OFF/PLY/STL atomically (temporary file, then rename); coordinates round-trip exactly "
      "(shortest form that reads back to the same double; binary PLY float64).");
  m.def("generate", [](const std::string& shape, int resolution, int genus, bool quads) {
        py::gil_scoped_release release;
        return Mesh{generate::shape(shape, resolution, genus, quads)};
      }, py::arg("shape"), py::arg("resolution") = 0, py::arg("genus") = 2, py::arg("quads") = false,
      "A built-in shape of `facet generate` (icosphere, torus, double-torus, hemisphere, hypar, cylinder, "
      "shell-roof, quad-grid, decocube); resolution 0 is the shape's default.");
  m.def("shape_names", &generate::shape_names);
}

}  // namespace facet::python

PYBIND11_MODULE(_facet, m) {
  namespace py = pybind11;
  using namespace facet::python;
  m.attr("__version__") = FACET_VERSION;
  // Exceptions: FacetError <- InputError <- TopologyError; FacetError <- IoError, SolverError.
  // Never destroyed (pointers): they must outlive every translated exception, and releasing them
  // after the interpreter has finalized would need the GIL.
  static auto* error = new py::exception<facet::Error>(m, "FacetError", PyExc_RuntimeError);
  static auto* input_error = new py::exception<facet::InputError>(m, "InputError", error->ptr());
  static auto* topology_error = new py::exception<facet::TopologyError>(m, "TopologyError", input_error->ptr());
  static auto* io_error = new py::exception<facet::IoError>(m, "IoError", error->ptr());
  static auto* solver_error = new py::exception<facet::SolverError>(m, "SolverError", error->ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const facet::TopologyError& e) {
      (*topology_error)(e.what());
    } catch (const facet::InputError& e) {
      (*input_error)(e.what());
    } catch (const facet::IoError& e) {
      (*io_error)(e.what());
    } catch (const facet::SolverError& e) {
      (*solver_error)(e.what());
    } catch (const facet::Error& e) {
      (*error)(e.what());
    }
  });
  bind_core(m);
  bind_planar(m);
  bind_spaceframe(m);
  bind_pointfold(m);
  py::module_ zome = m.def_submodule("zome", "The Zometool system in exact arithmetic (Chapter 8).");
  bind_zome(zome);
}
