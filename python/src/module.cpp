// The extension module arcik._arcik: the library's types and functions (python/arcik/__init__.py
// re-exports them). Exceptions: arcik::Error and its subclasses become Python exceptions that
// keep their fields (docs/python.md "Errors").

#include <pybind11/pybind11.h>

#include "arcik/errors.hpp"
#include "arcik/io/atomic_file.hpp"
#include "arcik/io/scene.hpp"
#include "common.hpp"

namespace py = pybind11;

namespace {

// A new exception class arcik.<name> deriving from `bases` (a tuple), with a docstring.
py::object exceptionClass(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string qualified = std::string("arcik.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!cls) throw py::error_already_set();
  py::object c = py::reinterpret_steal<py::object>(cls);
  m.attr(name) = c;
  return c;
}

// The exception classes, alive for the process (the translator below is a plain function).
struct Classes {
  PyObject* error = nullptr;
  PyObject* parameter = nullptr;
  PyObject* model = nullptr;
  PyObject* scene = nullptr;
  PyObject* output = nullptr;
};
Classes classes;

// Raises an instance of `cls` with `message` and the given attributes set on it.
void raise(PyObject* cls, const char* message, std::initializer_list<std::pair<const char*, py::object>> attrs) {
  py::object e = py::reinterpret_borrow<py::object>(cls)(message);
  for (const auto& [k, v] : attrs) e.attr(k) = v;
  PyErr_SetObject(cls, e.ptr());
}

}  // namespace

PYBIND11_MODULE(_arcik, m) {
  m.doc() = "arcik: collision-aware inverse kinematics and motion planning for continuum robots";

  py::object error = exceptionClass(m, "Error", py::make_tuple(py::handle(PyExc_RuntimeError)),
                                    "Base class of arcik's errors (arcik::Error).");
  py::tuple value_base = py::make_tuple(error, py::handle(PyExc_ValueError));
  py::object parameter_error = exceptionClass(
      m, "ParameterError", value_base,
      "An invalid parameter or option; .field names it (e.g. 'limit'), .message says why.");
  py::object model_error = exceptionClass(
      m, "ModelError", value_base,
      "An invalid robot description; .section (-1: the robot) and .field name the place, .message says why.");
  py::object scene_error = exceptionClass(
      m, "SceneError", value_base,
      "An invalid scene file; .file, .line, .column (1-based, 0 = unknown), .key and .message.");
  py::object output_error = exceptionClass(m, "OutputPathError", py::make_tuple(error, py::handle(PyExc_OSError)),
                                           "An output path that cannot be written.");

  classes = {error.release().ptr(), parameter_error.release().ptr(), model_error.release().ptr(),
             scene_error.release().ptr(), output_error.release().ptr()};
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const arcik::SceneError& e) {
      raise(classes.scene, e.what(),
            {{"file", py::str(e.file())}, {"line", py::int_(e.line())}, {"column", py::int_(e.column())},
             {"key", py::str(e.key())}, {"message", py::str(e.message())}});
    } catch (const arcik::ParameterError& e) {
      raise(classes.parameter, e.what(), {{"field", py::str(e.field())}, {"message", py::str(e.message())}});
    } catch (const arcik::ModelError& e) {
      raise(classes.model, e.what(),
            {{"section", py::int_(e.section())}, {"field", py::str(e.field())}, {"message", py::str(e.message())}});
    } catch (const arcik::OutputPathError& e) {
      raise(classes.output, e.what(), {});
    } catch (const arcik::Error& e) {
      raise(classes.error, e.what(), {});
    }
  });

  arcik::python::bindModel(m);
  arcik::python::bindIk(m);
  arcik::python::bindCollision(m);
  arcik::python::bindScene(m);
  arcik::python::bindBench(m);
  arcik::python::bindViewer(m);
}
