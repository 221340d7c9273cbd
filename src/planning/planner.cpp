#include "haf_grasp/planning/planner.hpp"
#include "haf_grasp/core/types.hpp"

#include "haf_grasp/planning/approach.hpp"
#include "haf_grasp/planning/collision.hpp"
#include "haf_grasp/planning/kinematics.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace haf_grasp {
namespace planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kNoIk:
      return "no_ik";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kApproachCollision:
      return "approach_collision";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kCancelled:
      return "cancelled";
    case PlanStatus::kEmptyCloud:
      return "empty_cloud";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kInternalError:
      return "internal_error";
  }
  return "unknown";
}

void PlannerParameters::validate() const {
  auto pos = [](double v, const char* n) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("PlannerParameters.") + n + " must be > 0");
  };
  auto nonneg = [](double v, const char* n) {
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("PlannerParameters.") + n + " must be >= 0");
  };
  pos(approach_start_distance, "approach_start_distance");
  pos(approach_step, "approach_step");
  nonneg(standoff_start, "standoff_start");
  pos(standoff_step, "standoff_step");
  nonneg(max_standoff, "max_standoff");
  if (finger_close_steps < 1)
    throw std::invalid_argument("PlannerParameters.finger_close_steps must be >= 1");
  nonneg(pre_grasp_distance, "pre_grasp_distance");
  nonneg(table_clearance, "table_clearance");
  nonneg(tilt_step, "tilt_step");
  nonneg(roll_step, "roll_step");
  if (ik_restarts < 0) throw std::invalid_argument("PlannerParameters.ik_restarts must be >= 0");
  pos(ik_position_tolerance, "ik_position_tolerance");
  pos(ik_orientation_tolerance, "ik_orientation_tolerance");
  if (ik_max_iterations < 1)
    throw std::invalid_argument("PlannerParameters.ik_max_iterations must be >= 1");
  pos(cell_size, "cell_size");
  nonneg(min_column_height, "min_column_height");
  nonneg(collision_padding, "collision_padding");
  pos(table_size, "table_size");
  pos(table_thickness, "table_thickness");
  pos(planning_time, "planning_time");
  pos(total_time, "total_time");
  pos(state_check_resolution, "state_check_resolution");
  if (state_check_resolution > 1)
    throw std::invalid_argument("PlannerParameters.state_check_resolution must be <= 1");
  nonneg(path_padding, "path_padding");
  pos(path_check_step, "path_check_step");
  pos(cartesian_step, "cartesian_step");
  nonneg(lift_height, "lift_height");
  pos(velocity_scale, "velocity_scale");
  if (velocity_scale > 1)
    throw std::invalid_argument("PlannerParameters.velocity_scale must be <= 1");
  pos(cartesian_speed, "cartesian_speed");
  pos(gripper_close_time, "gripper_close_time");
  pos(max_joint_jump, "max_joint_jump");
  pos(max_grasp_distance, "max_grasp_distance");
  static const char* known[] = {"RRTConnect", "RRT",       "RRTstar", "PRM", "KPIECE1",
                                "BKPIECE1",   "LBKPIECE1", "EST",     "SBL"};
  if (std::find_if(std::begin(known), std::end(known),
                   [&](const char* k) { return ompl_planner == k; }) == std::end(known))
    throw std::invalid_argument("PlannerParameters.ompl_planner: unknown planner '" + ompl_planner +
                                "'");
}

namespace {

using Clock = std::chrono::steady_clock;

CollisionParameters collisionParams(const PlannerParameters& p, double padding) {
  CollisionParameters c;
  c.cell_size = p.cell_size;
  c.min_column_height = p.min_column_height;
  c.padding = padding;
  c.table_size = p.table_size;
  c.table_thickness = p.table_thickness;
  return c;
}

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRT") return std::make_shared<og::RRT>(si);
  if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  if (name == "BKPIECE1") return std::make_shared<og::BKPIECE1>(si);
  if (name == "LBKPIECE1") return std::make_shared<og::LBKPIECE1>(si);
  if (name == "EST") return std::make_shared<og::EST>(si);
  if (name == "SBL") return std::make_shared<og::SBL>(si);
  return std::make_shared<og::RRTConnect>(si);
}

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b, double t) {
  std::vector<double> r(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + t * (b[i] - a[i]);
  return r;
}

}  // namespace

struct Planner::Impl {
  RobotModel robot;
  PlannerParameters params;
  Kinematics kin;

  Impl(RobotModel r, PlannerParameters p) : robot(std::move(r)), params(std::move(p)), kin(robot) {}

  struct Run {
    const PlanRequest& req;
    Termination term;         // the caller's, with the request's time budget
    std::string deadline;     // which deadline `term` has, for messages
    CollisionChecker exact;   // unpadded (approach, final checks)
    CollisionChecker padded;  // OMPL path
  };

  // The status and message of a run that its termination ended.
  static std::pair<PlanStatus, std::string> stopped(const Run& run, const std::string& where) {
    if (run.term.reason() == Termination::Reason::kCancelled)
      return {PlanStatus::kCancelled, "cancelled" + where};
    return {PlanStatus::kTimeout, run.deadline + where};
  }

  IkParameters ikParams() const {
    IkParameters k;
    k.restarts = params.ik_restarts;
    k.position_tolerance = params.ik_position_tolerance;
    k.orientation_tolerance = params.ik_orientation_tolerance;
    k.max_iterations = params.ik_max_iterations;
    k.random_seed = params.random_seed;
    return k;
  }

  // Straight Cartesian move of the TCP from `from` (joints q0) to pose `to`; every step IK-seeded
  // by the previous one and collision-checked with `mask`. kOk, or the failing step's status
  // (kNoIk, kNoPath) with `why`.
  PlanStatus cartesian(const Run& run, const std::vector<double>& q0, const Eigen::Isometry3d& from,
                       const Eigen::Isometry3d& to, const std::vector<double>& gripper,
                       const CheckMask& mask, bool exempt_last_fingers,
                       std::vector<std::vector<double>>* out, std::string* why) const {
    const double len = (to.translation() - from.translation()).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / params.cartesian_step)));
    const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
    IkParameters ik = ikParams();
    ik.restarts = 0;
    std::vector<double> prev = q0;
    out->assign(1, q0);
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = qa.slerp(t, qb).toRotationMatrix();
      pose.translation() = from.translation() + t * (to.translation() - from.translation());
      std::vector<double> q;
      if (!kin.ik(pose, {prev}, ik, &q)) {
        *why = "no IK on the straight path at " + std::to_string(t * len) + " m";
        return PlanStatus::kNoIk;
      }
      if (maxAbsDiff(q, prev) > params.max_joint_jump) {
        *why = "joint jump on the straight path (IK branch change)";
        return PlanStatus::kNoPath;
      }
      CheckMask m = mask;
      if (exempt_last_fingers && s == steps) m.fingers_vs_scene = false;
      // Dense check between steps (joint interpolation of the step).
      const int sub =
          std::max(1, static_cast<int>(std::ceil(maxAbsDiff(q, prev) / params.path_check_step)));
      for (int k = 1; k <= sub; ++k)
        if (run.exact.inCollision(lerp(prev, q, static_cast<double>(k) / sub), gripper, m)) {
          *why = "collision on the straight path at " + std::to_string(t * len) + " m";
          return PlanStatus::kNoPath;
        }
      out->push_back(q);
      prev = q;
    }
    return PlanStatus::kOk;
  }

  bool denseFree(const Run& run, const std::vector<std::vector<double>>& path) const {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const int sub = std::max(1, static_cast<int>(std::ceil(maxAbsDiff(path[i], path[i + 1]) /
                                                             params.path_check_step)));
      for (int k = 0; k <= sub; ++k)
        if (run.exact.inCollision(lerp(path[i], path[i + 1], static_cast<double>(k) / sub), {}))
          return false;
    }
    return true;
  }

  // OMPL joint path start -> goal. Returns waypoints or empty (`*stopped`: the run's termination
  // ended the search).
  std::vector<std::vector<double>> jointPath(const Run& run, const std::vector<double>& start,
                                             const std::vector<double>& goal, bool* stopped) const {
    const int n = robot.dof();
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds b(n);
    for (int i = 0; i < n; ++i) {
      b.setLow(i, robot.lower[i]);
      b.setHigh(i, robot.upper[i]);
    }
    space->setBounds(b);
    og::SimpleSetup ss(space);
    auto toVec = [n](const ob::State* s) {
      const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
      return std::vector<double>(r->values, r->values + n);
    };
    // Padded everywhere except close to the start and the goal (which only need to be free
    // unpadded: the grasp side is near the object by design).
    const double near = 0.05;
    ss.setStateValidityChecker([&, toVec](const ob::State* s) {
      const std::vector<double> q = toVec(s);
      if (maxAbsDiff(q, start) < near || maxAbsDiff(q, goal) < near)
        return !run.exact.inCollision(q, {});
      return !run.padded.inCollision(q, {});
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(params.state_check_resolution);
    ss.setPlanner(makePlanner(params.ompl_planner, ss.getSpaceInformation()));
    ob::ScopedState<> s0(space), s1(space);
    for (int i = 0; i < n; ++i) {
      s0[i] = start[i];
      s1[i] = goal[i];
    }
    ss.setStartAndGoalStates(s0, s1);
    const double limit = std::max(0.0, std::min(params.planning_time, run.term.remaining()));
    ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(limit),
        ob::PlannerTerminationCondition([&run] { return run.term.cancelled(); }));
    const ob::PlannerStatus st = ss.solve(ptc);
    if (st != ob::PlannerStatus::EXACT_SOLUTION) {
      *stopped = run.term();
      return {};
    }
    if (params.simplify) ss.simplifySolution(std::min(0.2, limit));
    std::vector<std::vector<double>> path;
    for (const ob::State* s : ss.getSolutionPath().getStates()) path.push_back(toVec(s));
    if (!denseFree(run, path)) return {};
    return path;
  }

  // The request's checks, in order; kOk with the clamped start state in `start`, or the
  // refusal (kInvalidInput, kEmptyCloud) with its message.
  PlanStatus validate(const PlanRequest& req, std::vector<double>* start, std::string* why) const {
    auto refuse = [why](PlanStatus s, const std::string& m) {
      *why = m;
      return s;
    };
    const int n = robot.dof();
    if (!req.robot.empty() && req.robot != robot.name)
      return refuse(PlanStatus::kInvalidInput,
                    "request is for robot '" + req.robot + "', planner has '" + robot.name + "'");
    if (!(req.max_time >= 0.0)) {
      std::ostringstream s;
      s << "max_time must be >= 0 s (got " << req.max_time << " s)";
      return refuse(PlanStatus::kInvalidInput, s.str());
    }
    *start = req.joint_state.empty() ? robot.home : req.joint_state;
    if (static_cast<int>(start->size()) != n)
      return refuse(PlanStatus::kInvalidInput, "joint_state has " + std::to_string(start->size()) +
                                                   " values, robot has " + std::to_string(n) +
                                                   " arm joints");
    for (int i = 0; i < n; ++i) {
      double& q = (*start)[static_cast<std::size_t>(i)];
      if (!std::isfinite(q))
        return refuse(PlanStatus::kInvalidInput,
                      "joint_state: '" + robot.arm_joint_names[i] + "' is not finite");
      if (q < robot.lower[i] - 1e-6 || q > robot.upper[i] + 1e-6)
        return refuse(PlanStatus::kInvalidInput,
                      "joint_state: '" + robot.arm_joint_names[i] + "' beyond its limits");
      q = std::clamp(q, robot.lower[i], robot.upper[i]);
    }
    if (req.cloud.empty()) return refuse(PlanStatus::kEmptyCloud, "the cloud is empty (no points)");
    std::size_t finite = 0;
    for (const auto& p : req.cloud) finite += p.allFinite();
    if (finite == 0)
      return refuse(PlanStatus::kEmptyCloud, "all " + std::to_string(req.cloud.size()) +
                                                 " points of the cloud are NaN or infinite");
    if (req.grasps.empty()) return refuse(PlanStatus::kInvalidInput, "no grasps to plan for");
    for (int gi = 0; gi < graspsTried(req); ++gi) {
      const std::string bad = graspProblem(req.grasps[static_cast<std::size_t>(gi)]);
      if (!bad.empty())
        return refuse(PlanStatus::kInvalidInput, "grasp " + std::to_string(gi) + ": " + bad);
    }
    return PlanStatus::kOk;
  }

  int graspsTried(const PlanRequest& req) const {
    const int all = static_cast<int>(req.grasps.size());
    return params.max_grasps > 0 ? std::min(params.max_grasps, all) : all;
  }

  // Empty if `g` can be planned for, else what is wrong with it.
  std::string graspProblem(const Grasp& g) const {
    if (!g.center.allFinite()) return "center is not finite";
    if (!g.approach.allFinite() || !g.closing.allFinite())
      return "approach and closing must be finite";
    if (g.approach.norm() < 1e-9 || g.closing.norm() < 1e-9)
      return "approach and closing must not be zero";
    if (std::abs(g.approach.normalized().dot(g.closing.normalized())) > 1e-3)
      return "approach and closing must be perpendicular";
    if (g.center.norm() > params.max_grasp_distance) {
      std::ostringstream s;
      s << "center is " << g.center.norm() << " m from the table origin (max_grasp_distance "
        << params.max_grasp_distance << " m)";
      return s.str();
    }
    return {};
  }

  // Variations: roll {0, -, +} x tilt {0, -, +}, each also flipped by pi (symmetric gripper),
  // the least changed first.
  std::vector<std::pair<double, double>> variations() const {
    std::vector<std::pair<double, double>> vars;
    const double r2 = params.roll_step / 2, t2 = params.tilt_step / 2;
    for (double dt : {0.0, -t2, t2})
      for (double dr : {0.0, -r2, r2}) {
        if ((dt != 0.0 && t2 == 0.0) || (dr != 0.0 && r2 == 0.0)) continue;
        vars.emplace_back(dr, dt);
        if (params.try_flipped_roll) vars.emplace_back(dr + kPi, dt);
      }
    std::sort(vars.begin(), vars.end(), [](const auto& a, const auto& b) {
      auto key = [](const std::pair<double, double>& v) {
        return std::abs(v.second) * 10 + std::abs(std::remainder(v.first, kPi)) +
               (std::abs(v.first) > 3 ? 0.01 : 0.0);
      };
      return key(a) < key(b);
    });
    return vars;
  }

  // Everything planned for one grasp variation.
  struct Candidate {
    Grasp grasp;              // the variation
    ApproachResult approach;  // contact search
    Eigen::Isometry3d pre = Eigen::Isometry3d::Identity();
    std::vector<double> q_pre;
    std::vector<std::vector<double>> straight, lift, path;
    bool no_joint_path = false;  // OMPL found no path within planning_time (the costly failure)
  };

  // Plans one grasp variation from `start`: contact search, pre-grasp IK, straight final
  // approach, lift, joint path. kOk with `c` filled, or the failing step's status and `why`.
  PlanStatus planVariation(const Run& run, const std::vector<double>& start, Candidate* c,
                           std::string* why) const {
    c->approach = simulateApproach(run.exact, c->grasp, params);
    const ApproachResult& ap = c->approach;
    if (!ap.ok) {
      *why = ap.failure;
      return PlanStatus::kApproachCollision;
    }
    if (!robot.gripper_joint_names.empty() && !ap.touches[0] && !ap.touches[1]) {
      *why = "the fingers close on nothing";
      return PlanStatus::kApproachCollision;
    }
    c->pre = ap.grasp_pose;
    c->pre.translation() -= c->grasp.approach.normalized() * params.pre_grasp_distance;
    auto freeExact = [&](const std::vector<double>& q) { return !run.exact.inCollision(q, {}); };
    if (!kin.ik(c->pre, {start, robot.home}, ikParams(), &c->q_pre, freeExact)) {
      *why = "no collision-free IK for the pre-grasp";
      return PlanStatus::kNoIk;
    }
    const std::vector<double> open = robot.gripperPositions(robot.max_opening_width);
    PlanStatus st = cartesian(run, c->q_pre, c->pre, ap.grasp_pose, open, CheckMask{}, false,
                              &c->straight, why);
    if (st != PlanStatus::kOk) return st;
    Eigen::Isometry3d lifted = ap.grasp_pose;
    lifted.translation().z() += params.lift_height;
    CheckMask held;
    held.fingers_vs_scene = false;  // the fingers hold the object
    if (params.lift_height > 0) {
      st = cartesian(run, c->straight.back(), ap.grasp_pose, lifted, ap.closed_gripper, held, false,
                     &c->lift, why);
      if (st != PlanStatus::kOk) {
        *why = "lift: " + *why;
        return st;
      }
    }
    bool stopped_early = false;
    c->path = jointPath(run, start, c->q_pre, &stopped_early);
    if (c->path.empty()) {
      if (stopped_early) {
        const auto s = stopped(run, " while planning the path");
        *why = s.second;
        return s.first;
      }
      *why = "no collision-free joint path to the pre-grasp within " +
             std::to_string(params.planning_time) + " s";
      c->no_joint_path = true;
      return PlanStatus::kNoPath;
    }
    return PlanStatus::kOk;
  }

  // The trajectories and poses of a planned candidate into `res`.
  void fillResult(int gi, const Candidate& c, PlanResult* res) const {
    const ApproachResult& ap = c.approach;
    const std::vector<double>& q_grasp = c.straight.back();
    const std::vector<double> open = robot.gripperPositions(robot.max_opening_width);
    res->approach =
        timeParameterize(robot.arm_joint_names, c.path, robot.max_velocity, params.velocity_scale);
    std::vector<std::string> names = robot.arm_joint_names;
    names.insert(names.end(), robot.gripper_joint_names.begin(), robot.gripper_joint_names.end());
    std::vector<double> vmax = robot.max_velocity;
    vmax.insert(vmax.end(), robot.gripper_joint_names.size(),
                std::numeric_limits<double>::infinity());
    auto withGripper = [](std::vector<std::vector<double>> w, const std::vector<double>& gq) {
      for (auto& q : w) q.insert(q.end(), gq.begin(), gq.end());
      return w;
    };
    const double seg_time = params.cartesian_step / params.cartesian_speed;
    res->grasp = timeParameterize(names, withGripper(c.straight, open), vmax, params.velocity_scale,
                                  0.0, seg_time);
    if (!robot.gripper_joint_names.empty()) {
      TrajectoryPoint close;
      close.positions = withGripper({q_grasp}, ap.closed_gripper).front();
      close.velocities.assign(names.size(), 0.0);
      close.time_from_start = res->grasp.duration() + params.gripper_close_time;
      res->grasp.points.push_back(close);
    }
    res->lift = params.lift_height > 0
                    ? timeParameterize(names, withGripper(c.lift, ap.closed_gripper), vmax,
                                       params.velocity_scale, 0.0, seg_time)
                    : JointTrajectory{};
    res->grasp_index = gi;
    res->adjusted_grasp = c.grasp;
    res->adjusted_grasp.center = ap.grasp_pose.translation();
    res->adjusted_grasp.approach = c.grasp.approach.normalized();
    res->adjusted_grasp.closing = ap.grasp_pose.linear() * robot.closing_axis;
    for (int f = 0; f < 2; ++f)
      res->adjusted_grasp.finger_points[f] =
          res->adjusted_grasp.center +
          (f == 0 ? -1.0 : 1.0) * res->adjusted_grasp.closing * robot.max_opening_width / 2;
    res->adjusted_grasp.opening_width = robot.max_opening_width;
    res->standoff = ap.standoff;
    res->finger_contacts = ap.contacts;
    res->finger_touches = ap.touches;
    res->closed_width = ap.closed_width;
    res->pre_grasp_pose = c.pre;
    res->grasp_pose = ap.grasp_pose;
    res->pre_grasp_joints = c.q_pre;
    res->grasp_joints = q_grasp;
  }

  // How informative a failure is (the most informative one seen is reported).
  static int rank(PlanStatus s) {
    switch (s) {
      case PlanStatus::kNoPath:
        return 3;
      case PlanStatus::kNoIk:
        return 2;
      case PlanStatus::kApproachCollision:
        return 1;
      default:
        return 0;
    }
  }

  PlanResult plan(const PlanRequest& req, const Termination& stop) const {
    const auto t0 = Clock::now();
    PlanResult res;
    auto finish = [&](PlanStatus s, const std::string& msg) {
      res.status = s;
      res.message = msg;
      res.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
      return res;
    };
    std::vector<double> start;
    std::string why;
    const PlanStatus valid = validate(req, &start, &why);
    if (valid != PlanStatus::kOk) return finish(valid, why);

    const double budget = req.max_time > 0.0 ? req.max_time : params.total_time;
    std::ostringstream deadline;
    if (stop.remaining() < budget)
      deadline << "the caller's deadline passed";
    else
      deadline << (req.max_time > 0.0 ? "max_time " : "total_time ") << budget << " s exceeded";
    Run run{req, stop.within(budget), deadline.str(),
            CollisionChecker(robot, collisionParams(params, params.collision_padding)),
            CollisionChecker(
                robot, collisionParams(params, params.collision_padding + params.path_padding))};
    run.exact.setScene(req.cloud);
    run.padded.setScene(req.cloud);
    if (run.exact.inCollision(start, {}))
      return finish(PlanStatus::kInvalidInput, "the start joint state is in collision");

    const std::vector<std::pair<double, double>> vars = variations();
    PlanStatus worst = PlanStatus::kApproachCollision;  // most informative failure seen
    std::string last_msg;
    for (int gi = 0; gi < graspsTried(req); ++gi) {
      int path_failures = 0;
      for (std::size_t vi = 0; vi < vars.size(); ++vi) {
        if (params.max_path_failures_per_grasp > 0 &&
            path_failures >= params.max_path_failures_per_grasp)
          break;  // the next grasp: this one's neighbourhood has no joint path
        if (run.term()) {
          const auto s = stopped(run, "");
          return finish(s.first, s.second);
        }
        Candidate c;
        c.grasp =
            varyGrasp(req.grasps[static_cast<std::size_t>(gi)], vars[vi].first, vars[vi].second);
        const PlanStatus st = planVariation(run, start, &c, &why);
        if (st == PlanStatus::kTimeout || st == PlanStatus::kCancelled) return finish(st, why);
        if (st != PlanStatus::kOk) {
          path_failures += c.no_joint_path;
          res.attempts.push_back({gi, static_cast<int>(vi), st, why});
          if (rank(st) > rank(worst)) worst = st;
          last_msg = "grasp " + std::to_string(gi) + ": " + why;
          continue;
        }
        fillResult(gi, c, &res);
        res.attempts.push_back({gi, static_cast<int>(vi), PlanStatus::kOk, "planned"});
        return finish(PlanStatus::kOk, "grasp " + std::to_string(gi) + " (variation " +
                                           std::to_string(vi) + ") planned");
      }
    }
    return finish(worst, last_msg.empty() ? "no grasp could be planned"
                                          : "no grasp could be planned; last: " + last_msg);
  }
};

Planner::Planner(RobotModel robot, PlannerParameters params) {
  params.validate();
  if (robot.dof() == 0)
    throw std::invalid_argument("Planner: robot '" + robot.name + "' has no arm joints");
  static std::once_flag once;
  const unsigned int seed = params.random_seed;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    if (seed != 0) ompl::RNG::setSeed(seed);
  });
  impl_ = std::make_unique<Impl>(std::move(robot), std::move(params));
}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::plan(const PlanRequest& request, const Termination& stop) const {
  try {
    return impl_->plan(request, stop);
  } catch (const std::exception& e) {
    PlanResult r;
    r.status = PlanStatus::kInternalError;
    r.message = std::string("internal error: ") + e.what();
    return r;
  }
}
const RobotModel& Planner::robot() const { return impl_->robot; }
const PlannerParameters& Planner::parameters() const { return impl_->params; }

}  // namespace planning
}  // namespace haf_grasp
