// haf_grasp.Grasp, DetectionResult, Detector and load_cloud (doc/python.md).
#include "bindings.hpp"
#include "conversions.hpp"
#include "haf_grasp/core/types.hpp"
#include "parameters.hpp"

#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/io/grasp_output.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace haf_grasp {
namespace python {
namespace {

const ScalarFields<DetectorParameters>& detectorFields() {
  static const ScalarFields<DetectorParameters> f{
      {{"cell_size", &DetectorParameters::cell_size},
       {"max_auto_search_size", &DetectorParameters::max_auto_search_size},
       {"suppression_radius", &DetectorParameters::suppression_radius},
       {"min_center_height", &DetectorParameters::min_center_height},
       {"flat_object_height", &DetectorParameters::flat_object_height},
       {"flat_object_prominence", &DetectorParameters::flat_object_prominence},
       {"max_opening_width", &DetectorParameters::max_opening_width},
       {"search_score_offset", &DetectorParameters::search_score_offset}},
      {{"top_k", &DetectorParameters::top_k},
       {"picks_per_hypothesis", &DetectorParameters::picks_per_hypothesis},
       {"threads", &DetectorParameters::threads}},
      {},
      {{"fit_table", &DetectorParameters::fit_table},
       {"use_prefilter", &DetectorParameters::use_prefilter}},
      {}};
  return f;
}

std::vector<std::string> detectorParameterNames() {
  std::vector<std::string> n = detectorFields().names();
  for (const char* k : {"rolls", "tilts", "width_fractions", "search_center", "search_size",
                        "max_time", "quality_threshold", "table_from_input", "center_max_shift",
                        "center_drop", "min_finger_reach", "max_moment", "max_tilt_fraction"})
    n.emplace_back(k);
  return n;
}

// None or a 1-D list of numbers [rad or fraction]; an empty list means the default.
std::vector<double> doubles(const py::handle& v, const std::string& key) {
  if (v.is_none()) return {};
  const py::array a = py::module_::import("numpy").attr("asarray")(v, "float64");
  if (a.ndim() != 1) throw py::value_error(key + ": expected a list of numbers");
  return py::cast<std::vector<double>>(a.attr("tolist")());
}

// The fields that are not plain scalars (None = "unset", vectors, the 4x4 transform).
bool setSpecial(DetectorParameters& p, const std::string& key, const py::handle& v) {
  if (key == "rolls") {
    p.rolls = doubles(v, key);
  } else if (key == "tilts") {
    p.tilts = doubles(v, key);
  } else if (key == "width_fractions") {
    p.width_fractions = doubles(v, key);
  } else if (key == "search_center") {
    p.search_center_set = !v.is_none();
    p.search_center = p.search_center_set ? Vec3(vectorFromArray(v, 3, key)) : Vec3::Zero();
  } else if (key == "search_size") {
    p.search_size =
        v.is_none() ? Eigen::Vector2d::Zero() : Eigen::Vector2d(vectorFromArray(v, 2, key));
  } else if (key == "max_time") {
    p.max_time = v.is_none() ? std::numeric_limits<double>::infinity() : py::cast<double>(v);
  } else if (key == "quality_threshold") {
    p.quality_threshold = v.is_none() ? 0.0 : py::cast<double>(v);
  } else if (key == "center_max_shift") {  // DetectorParameters::centering (nested)
    p.centering.max_shift = py::cast<double>(v);
  } else if (key == "center_drop") {
    p.centering.drop = py::cast<double>(v);
  } else if (key == "min_finger_reach") {
    p.centering.min_reach = py::cast<double>(v);
  } else if (key == "max_moment") {  // DetectorParameters::balance
    p.balance.max_moment = py::cast<double>(v);
  } else if (key == "max_tilt_fraction") {
    p.balance.max_tilt_fraction = py::cast<double>(v);
  } else if (key == "table_from_input") {
    p.table_from_input_set = !v.is_none();
    p.table_from_input =
        p.table_from_input_set ? isometryFromArray(v, key) : Eigen::Isometry3d::Identity();
  } else {
    return false;
  }
  return true;
}

void applyDetectorParameters(DetectorParameters& p, const py::kwargs& kw, bool per_call) {
  for (const auto& item : kw) {
    const std::string key = py::str(item.first).cast<std::string>();
    if (per_call && key == "use_prefilter")
      throw py::type_error(
          "use_prefilter is fixed when the Detector is made: pass it to Detector()");
    if (!detectorFields().set(p, key, item.second) && !setSpecial(p, key, item.second))
      unknownParameter("Detector", key, detectorParameterNames());
  }
  p.validate();  // std::invalid_argument -> ValueError naming the field
}

py::dict detectorParameterDict(const DetectorParameters& p) {
  py::dict d;
  detectorFields().get(p, d);
  d["rolls"] = p.rolls;
  d["tilts"] = p.tilts;
  d["width_fractions"] = p.width_fractions;
  d["search_center"] = p.search_center_set ? py::cast(p.search_center) : py::none();
  d["search_size"] = p.search_size.isZero() ? py::none() : py::cast(p.search_size);
  d["max_time"] = std::isfinite(p.max_time) ? py::cast(p.max_time) : py::none();
  d["quality_threshold"] = p.quality_threshold > 0 ? py::cast(p.quality_threshold) : py::none();
  d["center_max_shift"] = p.centering.max_shift;
  d["center_drop"] = p.centering.drop;
  d["min_finger_reach"] = p.centering.min_reach;
  d["max_moment"] = p.balance.max_moment;
  d["max_tilt_fraction"] = p.balance.max_tilt_fraction;
  d["table_from_input"] =
      p.table_from_input_set ? py::cast(Eigen::Matrix4d(p.table_from_input.matrix())) : py::none();
  return d;
}

py::object jsonToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

std::string pathString(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

/// The Python Detector: the model is loaded once; per-call parameters make a new
/// GraspDetector around the same (immutable, shared) models (DetectorModels).
class Detector {
 public:
  Detector(const std::string& model_dir, const std::string& profile, const py::kwargs& kw)
      : model_dir_(model_dir), profile_(profile) {
    if (profile == "top") {
      params_ = DetectorParameters::top();
    } else if (profile == "full") {
      params_ = DetectorParameters::full();
    } else {
      throw py::value_error("profile must be 'top' or 'full', got '" + profile + "'");
    }
    applyDetectorParameters(params_, kw, false);
    try {
      models_ = DetectorModels::load(model_dir, params_.use_prefilter);
    } catch (const std::exception& e) {
      throw ModelError(std::string(e.what()));
    }
    detector_ = std::make_shared<const GraspDetector>(models_, params_);
  }

  DetectionResult detect(const py::handle& points, const py::object& png,
                         const py::object& sensor_origin, const py::kwargs& kw) const {
    pcl::PointCloud<pcl::PointXYZ> cloud = cloudFromArray(points, "points");
    std::shared_ptr<const GraspDetector> det = detector_;
    if (!kw.empty() || !sensor_origin.is_none()) {
      DetectorParameters p = params_;
      applyDetectorParameters(p, kw, true);
      if (!sensor_origin.is_none()) {  // the sensor's position in the input frame
        setSensorOrigin(cloud, vectorFromArray(sensor_origin, 3, "sensor_origin"));
        p.use_sensor_origin = true;
      }
      det = std::make_shared<const GraspDetector>(models_, p);
    }
    const std::string png_path = png.is_none() ? std::string() : pathString(png);
    py::gil_scoped_release release;
    DetectionResult r = det->detect(cloud);
    if (!png_path.empty()) writeGraspPicture(png_path, *det, cloud, r);
    return r;
  }

  py::dict parameters() const { return detectorParameterDict(params_); }
  const std::string& modelDir() const { return model_dir_; }
  const std::string& profile() const { return profile_; }

 private:
  std::string model_dir_, profile_;
  DetectorModels models_;  ///< loaded once, shared by every per-call detector
  DetectorParameters params_;
  std::shared_ptr<const GraspDetector> detector_;
};

std::string graspRepr(const Grasp& g) {
  std::ostringstream s;
  s.precision(4);
  s << "Grasp(score=" << g.score << ", center=[" << g.center.x() << ", " << g.center.y() << ", "
    << g.center.z() << "], roll=" << g.roll * 180 / kPi << " deg, tilt=" << g.tilt * 180 / kPi
    << " deg, opening_width=" << g.opening_width << ")";
  return s.str();
}

using FingerMatrix = Eigen::Matrix<double, 2, 3, Eigen::RowMajor>;

void bindGrasp(py::module_& m) {
  py::class_<Grasp>(
      m, "Grasp",
      "One parallel-jaw grasp; vectors [m] in the frame of the cloud given to detect() "
      "(doc/conventions.md). The fields of haf_detect's JSON.")
      .def(py::init<>())
      .def_readwrite("score", &Grasp::score, "eq. 5 value (integer part) + tie-break fraction")
      .def_readwrite("center", &Grasp::center, "[m] tool centre point on the top surface")
      .def_property(
          "finger_points",
          [](const Grasp& g) {
            FingerMatrix f;
            f.row(0) = g.finger_points[0].transpose();
            f.row(1) = g.finger_points[1].transpose();
            return f;
          },
          [](Grasp& g, const FingerMatrix& f) {
            g.finger_points = {Vec3(f.row(0).transpose()), Vec3(f.row(1).transpose())};
          },
          "(2, 3) [m] open fingertips, center -/+ closing * opening_width / 2")
      .def_readwrite("approach", &Grasp::approach, "unit: the direction the gripper moves")
      .def_readwrite("closing", &Grasp::closing, "unit: the axis the fingers close along")
      .def_readwrite("roll", &Grasp::roll, "[rad] closing axis about the table normal")
      .def_readwrite("tilt", &Grasp::tilt, "[rad] approach from the downward table normal")
      .def_readwrite("width_fraction", &Grasp::width_fraction, "pre-grasp opening / maximum")
      .def_readwrite("opening_width", &Grasp::opening_width, "[m] pre-grasp opening")
      .def(
          "to_dict", [](const Grasp& g) { return jsonToPython(toJson(g)); },
          "The grasp as haf_detect's JSON object (plain lists).")
      .def_static(
          "from_dict",
          [](const py::handle& d) {
            const std::string text =
                py::module_::import("json").attr("dumps")(d).cast<std::string>();
            try {
              return graspFromJson(nlohmann::json::parse(text));
            } catch (const nlohmann::json::exception& e) {
              throw py::value_error(std::string("not a grasp: ") + e.what());
            }
          },
          py::arg("d"),
          "A grasp from haf_detect's JSON object (e.g. one of json.load(f)['grasps']).")
      .def("__repr__", &graspRepr);
}

void bindResult(py::module_& m) {
  py::class_<DetectionResult>(
      m, "DetectionResult",
      "What Detector.detect() returns: the grasps (best first, in the input "
      "frame) and the status. Iterable and indexable like its grasps.")
      .def_readonly("grasps", &DetectionResult::grasps)
      .def_property_readonly(
          "status", [](const DetectionResult& r) { return toString(r.status); },
          "'ok', 'no_grasp', 'timeout' or 'threshold_reached'")
      .def_property_readonly(
          "table_from_input",
          [](const DetectionResult& r) { return Eigen::Matrix4d(r.table_from_input.matrix()); },
          "4x4: input frame -> table frame (z up, table top z = 0)")
      .def_readonly("search_center", &DetectionResult::search_center, "[m] table frame x, y")
      .def_readonly("search_size", &DetectionResult::search_size, "[m] along table x, y")
      .def_readonly("hypotheses_total", &DetectionResult::hypotheses_total)
      .def_readonly("hypotheses_done", &DetectionResult::hypotheses_done)
      .def_readonly("windows_classified", &DetectionResult::windows_classified)
      .def_readonly("grasps_unreachable", &DetectionResult::grasps_unreachable)
      .def_readonly("grasps_unbalanced", &DetectionResult::grasps_unbalanced)
      .def_readonly("timing_ms", &DetectionResult::timing_ms, "wall 'total', CPU per stage [ms]")
      .def_property_readonly("best_hypothesis",
                             [](const DetectionResult& r) {
                               py::dict d;
                               d["roll"] = r.best_hypothesis.roll;
                               d["tilt"] = r.best_hypothesis.tilt;
                               d["width_fraction"] = r.best_hypothesis.width_fraction;
                               return d;
                             })
      .def(
          "to_dict", [](const DetectionResult& r) { return jsonToPython(toJson(r)); },
          "The result as haf_detect's JSON (a dict of plain lists and numbers).")
      .def("__len__", [](const DetectionResult& r) { return r.grasps.size(); })
      .def("__getitem__",
           [](const DetectionResult& r, py::ssize_t i) {
             const auto n = static_cast<py::ssize_t>(r.grasps.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("grasp index out of range");
             return r.grasps[static_cast<std::size_t>(i)];
           })
      .def("__iter__", [](const DetectionResult& r) { return py::iter(py::cast(r.grasps)); })
      .def("__repr__", [](const DetectionResult& r) {
        return "DetectionResult(status='" + std::string(toString(r.status)) + "', " +
               std::to_string(r.grasps.size()) + " grasps)";
      });
}

void bindDetector(py::module_& m) {
  py::class_<Detector>(m, "Detector",
                       "HAF grasp detector (the one haf_detect runs). Keyword parameters are "
                       "DetectorParameters fields (doc/python.md); the model is loaded once.")
      .def(py::init<const std::string&, const std::string&, const py::kwargs&>(),
           py::arg("model_dir") = std::string(HAF_GRASP_DEFAULT_MODEL_DIR),
           py::arg("profile") = "top")
      .def("detect", &Detector::detect, py::arg("points"), py::kw_only(),
           py::arg("png") = py::none(), py::arg("sensor_origin") = py::none(),
           "detect(points, *, png=None, sensor_origin=None, **parameters) -> DetectionResult\n\n"
           "points: (N, 3) float32/float64 x, y, z [m] (NaN rows ignored), z up with the table at "
           "z = 0 unless fit_table or table_from_input say otherwise. Keyword parameters override "
           "the Detector's for this call. png: also write haf_detect's picture there. "
           "sensor_origin: "
           "(x, y, z) [m] of the sensor in the input frame (a camera-frame cloud: (0, 0, 0)); "
           "then finger zones must be seen from it (README, Seen finger zones). The GIL is "
           "released during the search. Raises ValueError for a bad array, DetectionError (a "
           "ValueError) for unusable input.")
      .def_property_readonly("parameters", &Detector::parameters)
      .def_property_readonly("model_dir", &Detector::modelDir)
      .def_property_readonly("profile", &Detector::profile);
}

}  // namespace

void unknownParameter(const std::string& owner, const std::string& key,
                      std::vector<std::string> known) {
  std::sort(known.begin(), known.end());
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  throw py::type_error(owner + ": unexpected parameter '" + key + "' (known: " + list + ")");
}

void bindDetection(py::module_& m) {
  bindGrasp(m);
  bindResult(m);
  bindDetector(m);
  m.def(
      "load_cloud",
      [](const py::handle& path) {
        const std::string p = pathString(path);
        pcl::PointCloud<pcl::PointXYZ> cloud;
        {
          py::gil_scoped_release release;
          cloud = loadCloud(p);
        }
        return cloudToArray(cloud);
      },
      py::arg("path"),
      "x, y, z of a PCD file (ascii, binary, binary_compressed) as an (N, 3) float32 array, "
      "NaN rows kept (as haf_detect reads it). Raises CloudReadError.");
}

}  // namespace python
}  // namespace haf_grasp
