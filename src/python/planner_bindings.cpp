// haf_grasp.Planner, PlanResult, Trajectory, robots() and RobotModelError (doc/python.md).
#include "bindings.hpp"
#include "conversions.hpp"
#include "parameters.hpp"

#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/planning/planner.hpp"
#include "haf_grasp/planning/robot_model.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>

namespace haf_grasp {
namespace python {
namespace {

using planning::JointTrajectory;
using planning::PlannerParameters;
using planning::PlanResult;
using planning::RobotModel;
using planning::RobotModelError;
using P = PlannerParameters;

const ScalarFields<P>& plannerFields() {
  static const ScalarFields<P> f{
      {{"approach_start_distance", &P::approach_start_distance},
       {"approach_step", &P::approach_step},
       {"standoff_start", &P::standoff_start},
       {"standoff_step", &P::standoff_step},
       {"max_standoff", &P::max_standoff},
       {"pre_grasp_distance", &P::pre_grasp_distance},
       {"table_clearance", &P::table_clearance},
       {"tilt_step", &P::tilt_step},
       {"roll_step", &P::roll_step},
       {"ik_position_tolerance", &P::ik_position_tolerance},
       {"ik_orientation_tolerance", &P::ik_orientation_tolerance},
       {"cell_size", &P::cell_size},
       {"min_column_height", &P::min_column_height},
       {"collision_padding", &P::collision_padding},
       {"table_size", &P::table_size},
       {"table_thickness", &P::table_thickness},
       {"planning_time", &P::planning_time},
       {"total_time", &P::total_time},
       {"state_check_resolution", &P::state_check_resolution},
       {"path_padding", &P::path_padding},
       {"path_check_step", &P::path_check_step},
       {"cartesian_step", &P::cartesian_step},
       {"lift_height", &P::lift_height},
       {"velocity_scale", &P::velocity_scale},
       {"cartesian_speed", &P::cartesian_speed},
       {"gripper_close_time", &P::gripper_close_time},
       {"max_joint_jump", &P::max_joint_jump}},
      {{"finger_close_steps", &P::finger_close_steps},
       {"max_grasps", &P::max_grasps},
       {"max_path_failures_per_grasp", &P::max_path_failures_per_grasp},
       {"ik_restarts", &P::ik_restarts},
       {"ik_max_iterations", &P::ik_max_iterations}},
      {{"random_seed", &P::random_seed}},
      {{"try_flipped_roll", &P::try_flipped_roll}, {"simplify", &P::simplify}},
      {{"ompl_planner", &P::ompl_planner}}};
  return f;
}

/// What Planner.plan() returns: the core's result and the transform the input was moved by.
struct PlanOutcome {
  PlanResult result;
  Eigen::Isometry3d table_from_input = Eigen::Isometry3d::Identity();
};

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Matrix positions(const JointTrajectory& t, bool velocities) {
  const auto n = static_cast<Eigen::Index>(t.joint_names.size());
  Matrix m(static_cast<Eigen::Index>(t.points.size()), n);
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto& v = velocities ? t.points[i].velocities : t.points[i].positions;
    for (Eigen::Index j = 0; j < n; ++j)
      m(static_cast<Eigen::Index>(i), j) =
          static_cast<std::size_t>(j) < v.size() ? v[static_cast<std::size_t>(j)] : std::nan("");
  }
  return m;
}

Eigen::VectorXd times(const JointTrajectory& t) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(t.points.size()));
  for (std::size_t i = 0; i < t.points.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = t.points[i].time_from_start;
  return v;
}

std::vector<Grasp> graspsFrom(const py::handle& grasps, Eigen::Isometry3d* table_from_input,
                              bool transform_given) {
  if (py::isinstance<DetectionResult>(grasps)) {
    const auto& r = grasps.cast<const DetectionResult&>();
    if (!transform_given) *table_from_input = r.table_from_input;
    return r.grasps;
  }
  if (py::isinstance<Grasp>(grasps)) return {grasps.cast<Grasp>()};
  try {
    return grasps.cast<std::vector<Grasp>>();
  } catch (const py::cast_error&) {
    throw py::type_error("grasps: expected a DetectionResult, a Grasp or a list of Grasp");
  }
}

class Planner {
 public:
  Planner(const std::string& robot, const std::string& robots_dir, const py::kwargs& kw) {
    PlannerParameters p;
    for (const auto& item : kw) {
      const std::string key = py::str(item.first).cast<std::string>();
      if (!plannerFields().set(p, key, item.second))
        unknownParameter("Planner", key, plannerFields().names());
    }
    p.validate();  // std::invalid_argument -> ValueError
    RobotModel model = planning::loadRobotModel(robots_dir, robot);
    planner_ = std::make_unique<planning::Planner>(std::move(model), p);
  }

  PlanOutcome plan(const py::handle& points, const py::handle& grasps,
                   const py::object& joint_state, const py::object& table_from_input) const {
    PlanOutcome out;
    const bool given = !table_from_input.is_none();
    if (given) out.table_from_input = isometryFromArray(table_from_input, "table_from_input");
    planning::PlanRequest req;
    for (const Grasp& g : graspsFrom(grasps, &out.table_from_input, given))
      req.grasps.push_back(transformed(g, out.table_from_input));
    req.cloud = finitePoints(cloudFromArray(points, "points"), out.table_from_input, "points");
    if (!joint_state.is_none()) {
      const auto js =
          vectorFromArray(joint_state, static_cast<int>(py::len(joint_state)), "joint_state");
      req.joint_state.assign(js.data(), js.data() + js.size());
    }
    req.robot = planner_->robot().name;
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);  // one plan() at a time per core Planner
    out.result = planner_->plan(req);
    return out;
  }

  const RobotModel& robot() const { return planner_->robot(); }
  py::dict parameters() const {
    py::dict d;
    plannerFields().get(planner_->parameters(), d);
    return d;
  }

 private:
  std::unique_ptr<planning::Planner> planner_;
  mutable std::mutex mutex_;
};

const char* robotCode(RobotModelError::Code c) {
  switch (c) {
    case RobotModelError::Code::kUnknownRobot:
      return "unknown_robot";
    case RobotModelError::Code::kMalformedUrdf:
      return "malformed_urdf";
    case RobotModelError::Code::kBadYaml:
      return "bad_yaml";
  }
  return "unknown";
}

void bindTrajectory(py::module_& m) {
  py::class_<JointTrajectory>(m, "Trajectory", "A timed joint trajectory (trajectory_msgs-like).")
      .def_readonly("joint_names", &JointTrajectory::joint_names)
      .def_property_readonly(
          "positions", [](const JointTrajectory& t) { return positions(t, false); },
          "(M, J) [rad | m], one row per point")
      .def_property_readonly(
          "velocities", [](const JointTrajectory& t) { return positions(t, true); },
          "(M, J) [rad/s | m/s] (NaN where not given)")
      .def_property_readonly("times", &times, "(M,) time_from_start [s]")
      .def_property_readonly("duration", &JointTrajectory::duration, "[s]")
      .def("__len__", [](const JointTrajectory& t) { return t.points.size(); })
      .def("__repr__", [](const JointTrajectory& t) {
        return "Trajectory(" + std::to_string(t.points.size()) + " points, " +
               std::to_string(t.duration()) + " s)";
      });
}

void bindResult(py::module_& m) {
  auto r = [](auto member) { return [member](const PlanOutcome& o) { return o.result.*member; }; };
  py::class_<PlanOutcome>(m, "PlanResult",
                          "What Planner.plan() returns; poses and points in the table frame.")
      .def_property_readonly(
          "status", [](const PlanOutcome& o) { return planning::toString(o.result.status); },
          "'ok', 'no_ik', 'no_path', 'approach_collision', 'timeout', "
          "'empty_cloud' or 'invalid_input'")
      .def_property_readonly(
          "ok", [](const PlanOutcome& o) { return o.result.status == planning::PlanStatus::kOk; })
      .def_property_readonly("message", r(&PlanResult::message))
      .def_property_readonly("grasp_index", r(&PlanResult::grasp_index), "index of the grasp used")
      .def_property_readonly("adjusted_grasp", r(&PlanResult::adjusted_grasp),
                             "the grasp used, after variation and standoff (table frame)")
      .def_property_readonly("standoff", r(&PlanResult::standoff), "[m]")
      .def_property_readonly("finger_contacts",
                             [](const PlanOutcome& o) {
                               Eigen::Matrix<double, 2, 3, Eigen::RowMajor> c;
                               c.row(0) = o.result.finger_contacts[0].transpose();
                               c.row(1) = o.result.finger_contacts[1].transpose();
                               return c;
                             })
      .def_property_readonly("finger_touches", r(&PlanResult::finger_touches))
      .def_property_readonly("closed_width", r(&PlanResult::closed_width), "[m]")
      .def_property_readonly(
          "pre_grasp_pose",
          [](const PlanOutcome& o) { return Eigen::Matrix4d(o.result.pre_grasp_pose.matrix()); })
      .def_property_readonly(
          "grasp_pose",
          [](const PlanOutcome& o) { return Eigen::Matrix4d(o.result.grasp_pose.matrix()); })
      .def_property_readonly("pre_grasp_joints", r(&PlanResult::pre_grasp_joints))
      .def_property_readonly("grasp_joints", r(&PlanResult::grasp_joints))
      .def_property_readonly("approach", r(&PlanResult::approach), "current state -> pre-grasp")
      .def_property_readonly("grasp", r(&PlanResult::grasp), "straight final approach and closing")
      .def_property_readonly("lift", r(&PlanResult::lift), "straight up by lift_height")
      .def_property_readonly("trajectories",
                             [](const PlanOutcome& o) {
                               py::dict d;
                               d["approach"] = o.result.approach;
                               d["grasp"] = o.result.grasp;
                               d["lift"] = o.result.lift;
                               return d;
                             })
      .def_property_readonly("attempts",
                             [](const PlanOutcome& o) {
                               py::list l;
                               for (const auto& a : o.result.attempts) {
                                 py::dict d;
                                 d["grasp"] = a.grasp_index;
                                 d["variation"] = a.variation;
                                 d["status"] = planning::toString(a.status);
                                 d["message"] = a.message;
                                 l.append(d);
                               }
                               return l;
                             })
      .def_property_readonly("planning_time", r(&PlanResult::planning_time), "[s] wall")
      .def_property_readonly(
          "table_from_input",
          [](const PlanOutcome& o) { return Eigen::Matrix4d(o.table_from_input.matrix()); })
      .def("__repr__", [](const PlanOutcome& o) {
        return "PlanResult(status='" + std::string(planning::toString(o.result.status)) +
               "', grasp_index=" + std::to_string(o.result.grasp_index) + ")";
      });
}

void bindPlanner(py::module_& m) {
  py::class_<Planner>(m, "Planner",
                      "Approach planner (haf_plan's): collision world, approach, IK, OMPL path. "
                      "Keyword parameters are PlannerParameters fields (doc/python.md).")
      .def(py::init<const std::string&, const std::string&, const py::kwargs&>(),
           py::arg("robot") = "schunk_lwa",
           py::arg("robots_dir") = std::string(HAF_GRASP_DEFAULT_ROBOTS_DIR))
      .def("plan", &Planner::plan, py::arg("points"), py::arg("grasps"), py::kw_only(),
           py::arg("joint_state") = py::none(), py::arg("table_from_input") = py::none(),
           "plan(points, grasps, *, joint_state=None, table_from_input=None) -> PlanResult\n\n"
           "points: (N, 3) float array in the input frame; grasps: a DetectionResult (its grasps "
           "and table_from_input are used), a Grasp or a list of Grasp, best first, in the input "
           "frame. table_from_input: 4x4, input -> table frame (default: the DetectionResult's, "
           "else identity). joint_state: arm joints (default: home). Bad input of the planner "
           "becomes a status; a bad array raises ValueError. The GIL is released while planning.")
      .def_property_readonly("robot", [](const Planner& p) { return p.robot().name; })
      .def_property_readonly("arm_joint_names",
                             [](const Planner& p) { return p.robot().arm_joint_names; })
      .def_property_readonly("home", [](const Planner& p) { return p.robot().home; })
      .def_property_readonly("parameters", &Planner::parameters);
}

}  // namespace

void bindPlanning(py::module_& m) {
  static py::handle robot_error =
      makeException(m, "RobotModelError", PyExc_ValueError,
                    "Unknown robot, malformed URDF or bad robot.yaml; `code` names the case.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const RobotModelError& e) {
      raiseWithCode(robot_error, e.what(), robotCode(e.code()));
    }
  });
  bindTrajectory(m);
  bindResult(m);
  bindPlanner(m);
  m.attr("DEFAULT_ROBOTS_DIR") = std::string(HAF_GRASP_DEFAULT_ROBOTS_DIR);
  m.def(
      "robots", [](const std::string& dir) { return planning::listRobots(dir); },
      py::arg("robots_dir") = std::string(HAF_GRASP_DEFAULT_ROBOTS_DIR),
      "Names of the robots in robots_dir (folders with robot.urdf and robot.yaml).");
}

}  // namespace python
}  // namespace haf_grasp
