#include "conversions.hpp"

#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/io/cloud_io.hpp"

#include <cmath>
#include <exception>

namespace haf_grasp {
namespace python {
namespace {

std::string shapeOf(const py::array& a) { return py::str(a.attr("shape")).cast<std::string>(); }
std::string dtypeOf(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// numpy.asarray(obj): lists and tuples become arrays; numpy's own ValueError (ragged lists)
// propagates with numpy's message.
py::array asArray(const py::handle& obj) {
  return py::module_::import("numpy").attr("asarray")(obj).cast<py::array>();
}

// Float arrays only: int, bool, complex, object or str data is refused rather than converted.
void requireFloat(const py::array& a, const std::string& what) {
  const char kind = a.dtype().kind();
  if (kind != 'f' || (a.itemsize() != 4 && a.itemsize() != 8))
    throw py::value_error(what + ": dtype must be float32 or float64, got " + dtypeOf(a));
}

// Parameter vectors and matrices: anything numpy turns into float64 (ints included).
py::array_t<double, py::array::c_style | py::array::forcecast> floatArray(const py::handle& obj,
                                                                          const std::string& what) {
  try {
    const py::array a = py::module_::import("numpy").attr("asarray")(obj, "float64");
    auto f = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!f) throw py::error_already_set();
    return f;
  } catch (const py::error_already_set& e) {
    throw py::value_error(what + ": expected numbers (" + std::string(e.what()) + ")");
  }
}

const char* codeName(DetectionError::Code c) {
  switch (c) {
    case DetectionError::Code::kEmptyCloud:
      return "empty_cloud";
    case DetectionError::Code::kNoFinitePoints:
      return "no_finite_points";
    case DetectionError::Code::kNoPointsInSearchArea:
      return "no_points_in_search_area";
    case DetectionError::Code::kTableNotFound:
      return "table_not_found";
    case DetectionError::Code::kBadSensorOrigin:
      return "bad_sensor_origin";
  }
  return "unknown";
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> cloudFromArray(const py::handle& points, const std::string& what) {
  const py::array a = asArray(points);
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(what + ": expected an (N, 3) array of x, y, z [m], got shape " +
                          shapeOf(a));
  requireFloat(a, what);
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!f) throw py::error_already_set();
  const auto v = f.unchecked<2>();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(static_cast<std::size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    cloud.points[static_cast<std::size_t>(i)] = pcl::PointXYZ(v(i, 0), v(i, 1), v(i, 2));
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = false;
  return cloud;
}

std::vector<Eigen::Vector3f> finitePoints(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                          const Eigen::Isometry3d& t, const std::string& what) {
  const Eigen::Isometry3f tf = t.cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      out.push_back(tf * Eigen::Vector3f(p.x, p.y, p.z));
  if (out.empty())
    throw py::value_error(what + ": no finite point (" + std::to_string(cloud.size()) +
                          " rows, all NaN or infinite)");
  return out;
}

Eigen::Isometry3d isometryFromArray(const py::handle& m, const std::string& what) {
  const auto a = floatArray(m, what);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(what + ": expected a 4x4 matrix, got shape " + shapeOf(a));
  const auto v = a.unchecked<2>();
  Eigen::Matrix4d t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t(r, c) = v(r, c);
  const Eigen::Matrix3d rot = t.topLeftCorner<3, 3>();
  if (!t.allFinite() || !(rot.transpose() * rot).isApprox(Eigen::Matrix3d::Identity(), 1e-4) ||
      rot.determinant() < 0 || !t.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)))
    throw py::value_error(what +
                          ": not a rigid transform (rotation + translation, last row 0 0 0 1)");
  Eigen::Isometry3d iso;
  iso.matrix() = t;
  return iso;
}

Eigen::VectorXd vectorFromArray(const py::handle& obj, int size, const std::string& what) {
  const auto a = floatArray(obj, what);
  if (a.ndim() != 1 || a.shape(0) != size)
    throw py::value_error(what + ": expected " + std::to_string(size) + " numbers, got shape " +
                          shapeOf(a));
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = a.at(i);
  if (!v.allFinite()) throw py::value_error(what + ": values must be finite");
  return v;
}

py::array_t<float> cloudToArray(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  py::array_t<float> out({static_cast<py::ssize_t>(cloud.size()), py::ssize_t{3}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    v(k, 0) = cloud.points[i].x;
    v(k, 1) = cloud.points[i].y;
    v(k, 2) = cloud.points[i].z;
  }
  return out;
}

py::handle makeException(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string full = std::string("haf_grasp.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // steals nothing: add_object takes its own reference
  return py::handle(type);               // our reference is kept for the life of the process
}

void raiseWithCode(py::handle type, const std::string& message, const char* code) {
  py::object e = type(message);
  e.attr("code") = code;
  PyErr_SetObject(type.ptr(), e.ptr());
}

void registerExceptions(py::module_& m) {
  static py::handle detection = makeException(
      m, "DetectionError", PyExc_ValueError,
      "Input that makes detection impossible (empty cloud, all NaN, nothing in the search area, "
      "no table). A ValueError; `code` names the case.");
  static py::handle cloud_read =
      makeException(m, "CloudReadError", PyExc_OSError,
                    "A PCD file that cannot be read. `code`: 'cannot_open' or 'corrupt'.");
  static py::handle model =
      makeException(m, "ModelError", PyExc_RuntimeError,
                    "A model folder that is missing or corrupt (names the file and the problem).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const DetectionError& e) {
      raiseWithCode(detection, e.what(), codeName(e.code()));
    } catch (const CloudReadError& e) {
      raiseWithCode(cloud_read, e.what(),
                    e.code() == CloudReadError::Code::kCannotOpen ? "cannot_open" : "corrupt");
    } catch (const ModelError& e) {
      raiseWithCode(model, e.what(), "model");
    }
  });
}

}  // namespace python
}  // namespace haf_grasp
