// numpy <-> core conversions and the Python exceptions of the haf_grasp module (doc/python.md).
#pragma once

#include "haf_grasp/core/types.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <stdexcept>
#include <string>
#include <vector>

namespace haf_grasp {
namespace python {

namespace py = pybind11;

/// An (N, 3) float32/float64 array-like of x, y, z [m] as a PCL cloud (NaN rows kept).
/// @throw py::value_error naming @p what for another shape or dtype (int, bool, object, str...).
pcl::PointCloud<pcl::PointXYZ> cloudFromArray(const py::handle& points, const std::string& what);

/// The finite rows of @p cloud, moved by @p t (e.g. into the table frame).
/// @throw py::value_error naming @p what when no row is finite.
std::vector<Eigen::Vector3f> finitePoints(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                          const Eigen::Isometry3d& t, const std::string& what);

/// A 4x4 rigid transform (array-like). @throw py::value_error naming @p what if it is not one.
Eigen::Isometry3d isometryFromArray(const py::handle& m, const std::string& what);

/// Fixed-size float vector (e.g. search_center). @throw py::value_error naming @p what.
Eigen::VectorXd vectorFromArray(const py::handle& v, int size, const std::string& what);

/// The cloud as an (N, 3) float32 array.
py::array_t<float> cloudToArray(const pcl::PointCloud<pcl::PointXYZ>& cloud);

/// A model folder that cannot be loaded (raised in Python as haf_grasp.ModelError).
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Makes a Python exception class haf_grasp.<name> derived from @p base, added to @p m.
/// The returned handle stays valid for the life of the process.
py::handle makeException(py::module_& m, const char* name, PyObject* base, const char* doc);

/// Sets the Python error @p type(@p message) with the attribute `code` = @p code.
void raiseWithCode(py::handle type, const std::string& message, const char* code);

/// Registers DetectionError, CloudReadError and ModelError on @p m and the translator that
/// raises them (with a `code` attribute) for the core's exceptions.
void registerExceptions(py::module_& m);

}  // namespace python
}  // namespace haf_grasp
