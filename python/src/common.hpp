#pragma once
// Shared by the binding files: numpy argument checks (shape, dtype, finiteness, contiguity),
// results as numpy arrays, and running library calls with the GIL released and Ctrl-C turned
// into the library's stop request.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "arcik/ik/params.hpp"

namespace arcik::python {

namespace py = pybind11;

// A 1-D argument of `size` entries (-1: any) from a numpy array or a sequence of numbers.
// numpy arrays must be float64 or an integer type and C-contiguous; every entry finite.
// Raises TypeError / ValueError naming `what`.
Eigen::VectorXd vectorArg(const py::handle& obj, const char* what, Eigen::Index size = -1);
Eigen::Vector3d vector3Arg(const py::handle& obj, const char* what);
// A (rows, cols) argument (-1: any) with the same rules, copied into a column-major matrix.
Eigen::MatrixXd matrixArg(const py::handle& obj, const char* what, Eigen::Index rows, Eigen::Index cols);

// A C-contiguous (N, cols) float64 array seen without a copy as the cols x N column-major matrix
// of its rows (integer arrays are converted once). Checks shape, dtype and finiteness.
struct RowsArg {
  py::array_t<double, py::array::c_style> array;  // owns or references the data
  Eigen::Map<const Eigen::MatrixXd> columns{nullptr, 0, 0};
};
RowsArg rowsArg(const py::handle& obj, const char* what, Eigen::Index cols);
// Whether every entry is finite (vectorised; no early exit).
bool allFinite(const double* data, std::ptrdiff_t count);

// A pose: None (identity), a 3-vector (translation) or a 4x4 homogeneous matrix.
Eigen::Isometry3d poseArg(const py::handle& obj, const char* what);

// A number for a repr (%.6g).
std::string number(double x);

py::array_t<double> toArray(const Eigen::VectorXd& v);
py::array_t<double> toArray(const Eigen::MatrixXd& m);  // (rows, cols), row-major copy
py::array_t<double> toArray(const Eigen::Isometry3d& pose);  // 4x4
// Points (3 x N columns) as an (N, 3) array.
py::array_t<double> pointsArray(const Eigen::Matrix<double, 3, Eigen::Dynamic>& points);
py::array_t<double> pointsArray(const std::vector<Eigen::Vector3d>& points);
// Configurations as an (N, n) array (n = `width` when the list is empty).
py::array_t<double> rowsArray(const std::vector<Eigen::VectorXd>& rows, Eigen::Index width);

// Keyword arguments as a solver's parameter map: bool, int, float and str values; "a__b" names
// the nested parameter "a.b".
ParamMap paramMap(const py::dict& kwargs);
py::dict paramDict(const ParamMap& params);

// Runs `work` with the GIL released. On the main thread it runs on a worker thread while this
// thread checks for Python signals every few milliseconds: a KeyboardInterrupt sets `stop` and
// the work ends with what it has (the interrupt is consumed and `interrupted` set); any other
// exception from a signal handler is raised once the work has ended. Elsewhere it runs in
// place (only the main thread receives signals).
void runReleased(const std::function<void()>& work, std::atomic<bool>& stop, bool* interrupted = nullptr);

void bindModel(py::module_& m);
void bindIk(py::module_& m);
void bindCollision(py::module_& m);
void bindScene(py::module_& m);
void bindBench(py::module_& m);
void bindViewer(py::module_& m);

}  // namespace arcik::python
