// RobotModel loading: urdfdom for robot.urdf, yaml-cpp for robot.yaml.
#include "haf_grasp/planning/robot_model.hpp"

#include "haf_grasp/core/types.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace haf_grasp {
namespace planning {
namespace {

namespace fs = std::filesystem;
using Code = RobotModelError::Code;

std::string readFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw RobotModelError(Code::kUnknownRobot, path + ": " + what + " not found");
  std::ifstream in(path);
  if (!in) throw RobotModelError(Code::kUnknownRobot, path + ": cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Eigen::Isometry3d toIso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

Eigen::Isometry3d xyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = xyz;
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

struct Yaml {
  std::string path;
  YAML::Node root;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw RobotModelError(Code::kBadYaml, path + ": " + key + ": " + what);
  }
  YAML::Node need(const std::string& key) const {
    const YAML::Node n = root[key];
    if (!n) fail(key, "missing");
    return n;
  }
  std::string str(const std::string& key) const {
    try {
      return need(key).as<std::string>();
    } catch (const YAML::Exception&) {
      fail(key, "not a string");
    }
  }
  double num(const std::string& key) const {
    try {
      const double v = need(key).as<double>();
      if (!std::isfinite(v)) fail(key, "not finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(key, "not a number");
    }
  }
  std::vector<double> nums(const YAML::Node& n, const std::string& key, int size = -1) const {
    std::vector<double> v;
    try {
      if (!n.IsSequence()) fail(key, "not a list");
      for (const auto& e : n) v.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "not a list of numbers");
    }
    for (double x : v)
      if (!std::isfinite(x)) fail(key, "not finite");
    if (size >= 0 && static_cast<int>(v.size()) != size)
      fail(key, "needs " + std::to_string(size) + " numbers, has " + std::to_string(v.size()));
    return v;
  }
  std::vector<double> nums(const std::string& key, int size = -1) const {
    return nums(need(key), key, size);
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const {
    const auto v = nums(n, key, 3);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  std::vector<std::string> strs(const std::string& key, bool required = true) const {
    std::vector<std::string> v;
    const YAML::Node n = root[key];
    if (!n) {
      if (required) fail(key, "missing");
      return v;
    }
    try {
      if (!n.IsSequence()) fail(key, "not a list");
      for (const auto& e : n) v.push_back(e.as<std::string>());
    } catch (const YAML::Exception&) {
      fail(key, "not a list of names");
    }
    return v;
  }
  Eigen::Isometry3d pose(const std::string& key) const {
    const YAML::Node n = need(key);
    if (!n.IsMap() || !n["xyz"] || !n["rpy"]) fail(key, "needs {xyz: [x, y, z], rpy: [r, p, y]}");
    return xyzRpy(vec3(n["xyz"], key + ".xyz"), vec3(n["rpy"], key + ".rpy"));
  }
};

}  // namespace

std::vector<double> RobotModel::gripperPositions(double opening_width) const {
  const double f =
      max_opening_width > 0 ? std::clamp(opening_width / max_opening_width, 0.0, 1.0) : 0.0;
  std::vector<double> q(gripper_joint_names.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = gripper_closed[i] + f * (gripper_open[i] - gripper_closed[i]);
  return q;
}

int RobotModel::linkIndex(const std::string& link) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link) return static_cast<int>(i);
  return -1;
}

Eigen::Matrix3d RobotModel::graspFrameFromTcp() const {
  // Columns of tcp_from_grasp are the grasp axes in TCP coordinates: x = closing, z = -approach.
  Eigen::Matrix3d tcp_from_grasp;
  const Eigen::Vector3d x = closing_axis.normalized();
  const Eigen::Vector3d z = -approach_axis.normalized();
  tcp_from_grasp.col(0) = x;
  tcp_from_grasp.col(1) = z.cross(x);
  tcp_from_grasp.col(2) = z;
  return tcp_from_grasp.transpose();
}

namespace {

Yaml parseYaml(const std::string& yaml_path, const std::string& yaml_text) {
  Yaml y{yaml_path, {}};
  try {
    y.root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw RobotModelError(Code::kBadYaml, yaml_path + ": not valid YAML (" + e.msg + " at line " +
                                              std::to_string(e.mark.line + 1) + ")");
  }
  if (!y.root.IsMap()) throw RobotModelError(Code::kBadYaml, yaml_path + ": not a YAML map");
  return y;
}

// urdfdom links each parent to its children by shared_ptr: a link that is the child of two
// joints, or a cycle of parents, makes a reference cycle that it never frees (found by the
// robot fuzz harness), whether it then accepts the file or not. The joint tree is checked here
// first, from the XML.
void checkJointTree(const std::string& urdf_path, const std::string& xml) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw RobotModelError(Code::kMalformedUrdf,
                          urdf_path + ": not well-formed XML (" + doc.ErrorName() + ")");
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;                                      // urdfdom names this error
  std::map<std::string, std::string> parent_of, joint_of;  // child link -> parent link, joint
  for (const auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const auto* parent = j->FirstChildElement("parent");
    const auto* child = j->FirstChildElement("child");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    if (!p || !c) continue;  // urdfdom names this error
    const char* name = j->Attribute("name");
    const std::string joint = name ? name : "?";
    if (!parent_of.emplace(c, p).second)
      throw RobotModelError(Code::kMalformedUrdf, urdf_path + ": link '" + c +
                                                      "' is the child of two joints ('" +
                                                      joint_of[c] + "' and '" + joint + "')");
    joint_of[c] = joint;
  }
  for (const auto& [link, parent] : parent_of) {
    std::string l = parent;
    for (std::size_t steps = 0; parent_of.count(l); ++steps) {
      if (l == link || steps > parent_of.size())
        throw RobotModelError(Code::kMalformedUrdf,
                              urdf_path + ": the parents of link '" + link + "' form a cycle");
      l = parent_of.at(l);
    }
  }
}

// The links from base_link to tip_link (both named in the YAML), base first.
std::vector<urdf::LinkConstSharedPtr> armChain(const urdf::ModelInterface& urdf,
                                               const RobotModel& m) {
  if (!urdf.getLink(m.base_link))
    throw RobotModelError(Code::kMalformedUrdf, m.urdf_path + ": no link '" + m.base_link +
                                                    "' (base_link in " + m.yaml_path + ")");
  if (!urdf.getLink(m.tip_link))
    throw RobotModelError(Code::kMalformedUrdf, m.urdf_path + ": no link '" + m.tip_link +
                                                    "' (tip_link in " + m.yaml_path + ")");
  std::vector<urdf::LinkConstSharedPtr> chain;  // tip -> base
  // Bounded by the link count: a malformed URDF can make the parent links a cycle.
  for (urdf::LinkConstSharedPtr l = urdf.getLink(m.tip_link);
       l && chain.size() <= urdf.links_.size(); l = l->getParent()) {
    chain.push_back(l);
    if (l->name == m.base_link) break;
  }
  if (chain.empty() || chain.back()->name != m.base_link)
    throw RobotModelError(Code::kMalformedUrdf, m.urdf_path + ": tip_link '" + m.tip_link +
                                                    "' is not below base_link '" + m.base_link +
                                                    "'");
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// Placement, TCP, axes and gripper of robot.yaml.
void readPlacementAndGripper(const Yaml& y, RobotModel* m) {
  m->table_from_base = y.pose("base_pose");
  m->tip_from_tcp = y.pose("tcp");
  m->approach_axis = y.vec3(y.need("approach_axis"), "approach_axis");
  m->closing_axis = y.vec3(y.need("closing_axis"), "closing_axis");
  if (m->approach_axis.norm() < 1e-9 || m->closing_axis.norm() < 1e-9)
    y.fail("approach_axis/closing_axis", "zero vector");
  m->approach_axis.normalize();
  m->closing_axis.normalize();
  if (std::abs(m->approach_axis.dot(m->closing_axis)) > 1e-6)
    y.fail("closing_axis", "not perpendicular to approach_axis");
  m->max_opening_width = y.num("max_opening_width");
  if (!(m->max_opening_width > 0)) y.fail("max_opening_width", "must be > 0");
  m->gripper_joint_names = y.strs("gripper_joints", false);
  const int ng = static_cast<int>(m->gripper_joint_names.size());
  m->gripper_open = ng ? y.nums("gripper_open", ng) : std::vector<double>{};
  m->gripper_closed = ng ? y.nums("gripper_closed", ng) : std::vector<double>{};
}

// The joint from a link's parent (type, origin, axis) into `li`.
void readJoint(const urdf::Joint& j, const std::string& urdf_path, LinkInfo* li) {
  li->joint = j.name;
  li->parent_from_joint = toIso(j.parent_to_joint_origin_transform);
  li->axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::FIXED:
      li->joint_type = LinkInfo::JointType::kFixed;
      break;
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      li->joint_type = LinkInfo::JointType::kRevolute;
      break;
    case urdf::Joint::PRISMATIC:
      li->joint_type = LinkInfo::JointType::kPrismatic;
      break;
    default:
      throw RobotModelError(
          Code::kMalformedUrdf,
          urdf_path + ": joint '" + j.name +
              "': only fixed, revolute, continuous and prismatic joints are supported");
  }
  if (li->joint_type != LinkInfo::JointType::kFixed && li->axis.norm() < 1e-9)
    throw RobotModelError(Code::kMalformedUrdf,
                          urdf_path + ": joint '" + j.name + "' has a zero axis");
  if (li->joint_type != LinkInfo::JointType::kFixed) li->axis.normalize();
}

// One collision element of link `link` as a primitive.
CollisionShape collisionShape(const urdf::Collision& c, const std::string& link,
                              const std::string& urdf_path) {
  CollisionShape s;
  s.link_from_shape = toIso(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto* b = static_cast<const urdf::Box*>(c.geometry.get());
      s.type = CollisionShape::Type::kBox;
      s.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto* b = static_cast<const urdf::Cylinder*>(c.geometry.get());
      s.type = CollisionShape::Type::kCylinder;
      s.size = Eigen::Vector3d(b->radius, b->length, 0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto* b = static_cast<const urdf::Sphere*>(c.geometry.get());
      s.type = CollisionShape::Type::kSphere;
      s.size = Eigen::Vector3d(b->radius, 0, 0);
      break;
    }
    default:
      throw RobotModelError(
          Code::kMalformedUrdf,
          urdf_path + ": link '" + link +
              "': collision meshes are not supported (use box, cylinder, sphere)");
  }
  if (!(s.size.maxCoeff() > 0))
    throw RobotModelError(Code::kMalformedUrdf,
                          urdf_path + ": link '" + link + "': empty collision primitive");
  return s;
}

// The whole link tree below `root` (parents before children) into m->links; link index by name.
// @throw RobotModelError when a link is reached twice.
std::map<std::string, int> readLinkTree(const urdf::LinkConstSharedPtr& root, RobotModel* m) {
  std::map<std::string, int> index;
  std::function<void(const urdf::LinkConstSharedPtr&, int)> add =
      [&](const urdf::LinkConstSharedPtr& l, int parent) {
        // urdfdom accepts a link that is the child of two joints, and so cycles of parents.
        if (index.count(l->name))
          throw RobotModelError(Code::kMalformedUrdf,
                                m->urdf_path + ": link '" + l->name +
                                    "' is reached twice below base_link (two parent joints or "
                                    "a cycle)");
        LinkInfo li;
        li.name = l->name;
        li.parent = parent;
        if (parent >= 0) readJoint(*l->parent_joint, m->urdf_path, &li);
        for (const auto& c : l->collision_array)
          if (c && c->geometry) li.shapes.push_back(collisionShape(*c, l->name, m->urdf_path));
        const int me = static_cast<int>(m->links.size());
        index[li.name] = me;
        m->links.push_back(li);
        for (const auto& c : l->child_links) add(c, me);
      };
  add(root, -1);
  return index;
}

// Arm joints along the chain; limits from the URDF.
void readArmJoints(const std::vector<urdf::LinkConstSharedPtr>& chain,
                   const std::map<std::string, int>& index, RobotModel* m) {
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const auto& j = chain[k]->parent_joint;
    if (j->type == urdf::Joint::FIXED) continue;
    const int li = index.at(chain[k]->name);
    m->links[li].arm_joint = static_cast<int>(m->arm_joint_names.size());
    m->arm_joint_names.push_back(j->name);
    double lo = -kPi, hi = kPi, vel = 1.0;
    if (j->limits) {
      vel = j->limits->velocity;
      if (j->type != urdf::Joint::CONTINUOUS) {
        lo = j->limits->lower;
        hi = j->limits->upper;
      }
    }
    if (!(hi > lo) || !(vel > 0))
      throw RobotModelError(Code::kMalformedUrdf,
                            m->urdf_path + ": joint '" + j->name +
                                "' needs <limit> with lower < upper and velocity > 0");
    m->lower.push_back(lo);
    m->upper.push_back(hi);
    m->max_velocity.push_back(vel);
  }
  if (m->arm_joint_names.empty())
    throw RobotModelError(Code::kMalformedUrdf, m->urdf_path + ": no movable joint between '" +
                                                    m->base_link + "' and '" + m->tip_link + "'");
}

// Gripper joints, and which links are the hand and the fingers.
void markGripperAndHand(const std::map<std::string, int>& index, RobotModel* m) {
  const std::string& urdf_path = m->urdf_path;
  for (int g = 0; g < static_cast<int>(m->gripper_joint_names.size()); ++g) {
    const auto& jn = m->gripper_joint_names[g];
    int found = -1;
    for (std::size_t i = 0; i < m->links.size(); ++i)
      if (m->links[i].joint == jn) found = static_cast<int>(i);
    if (found < 0)
      throw RobotModelError(Code::kMalformedUrdf, urdf_path + ": no gripper joint '" + jn +
                                                      "' (gripper_joints in " + m->yaml_path + ")");
    if (m->links[found].joint_type == LinkInfo::JointType::kFixed)
      throw RobotModelError(Code::kMalformedUrdf,
                            urdf_path + ": gripper joint '" + jn + "' is fixed");
    m->links[found].gripper_joint = g;
  }
  const int tip = index.at(m->tip_link);
  for (std::size_t i = 0; i < m->links.size(); ++i) {
    auto& li = m->links[i];
    bool hand = false, finger = false;
    for (int a = static_cast<int>(i); a >= 0; a = m->links[a].parent) {
      if (m->links[a].gripper_joint >= 0) finger = true;
      if (a == tip) hand = true;
    }
    li.is_hand = hand;
    li.is_finger = finger && hand;
    // Movable joints other than arm/gripper joints below the base are not supported.
    if (li.parent >= 0 && li.joint_type != LinkInfo::JointType::kFixed && li.arm_joint < 0 &&
        li.gripper_joint < 0)
      throw RobotModelError(Code::kMalformedUrdf,
                            urdf_path + ": joint '" + li.joint +
                                "' is neither an arm joint nor listed in gripper_joints of " +
                                m->yaml_path);
  }
}

// The home pose and the allowed collision pairs of robot.yaml (needs the links and limits).
void readHomeAndAllowedCollisions(const Yaml& y, RobotModel* m) {
  const int dof = m->dof();
  m->home = y.nums("home", dof);
  for (int i = 0; i < dof; ++i)
    if (m->home[i] < m->lower[i] - 1e-9 || m->home[i] > m->upper[i] + 1e-9)
      y.fail("home", "joint '" + m->arm_joint_names[i] + "' outside its limits");
  for (std::size_t i = 1; i < m->links.size(); ++i)
    m->allowed_collisions.emplace_back(m->links[i].parent, static_cast<int>(i));
  if (const YAML::Node ac = y.root["allowed_collisions"]) {
    if (!ac.IsSequence()) y.fail("allowed_collisions", "not a list of [link, link] pairs");
    for (const auto& p : ac) {
      std::vector<std::string> v;
      try {
        for (const auto& e : p) v.push_back(e.as<std::string>());
      } catch (const YAML::Exception&) {
        y.fail("allowed_collisions", "not a list of [link, link] pairs");
      }
      if (v.size() != 2) y.fail("allowed_collisions", "each entry needs two link names");
      const int a = m->linkIndex(v[0]), b = m->linkIndex(v[1]);
      if (a < 0 || b < 0)
        y.fail("allowed_collisions", "unknown link '" + (a < 0 ? v[0] : v[1]) + "'");
      m->allowed_collisions.emplace_back(a, b);
    }
  }
}

}  // namespace

RobotModel loadRobotModelFiles(const std::string& name, const std::string& urdf_path,
                               const std::string& yaml_path) {
  RobotModel m;
  m.name = name;
  m.urdf_path = urdf_path;
  m.yaml_path = yaml_path;
  m.urdf_xml = readFile(urdf_path, "robot.urdf");
  const Yaml y = parseYaml(yaml_path, readFile(yaml_path, "robot.yaml"));
  // urdfdom prints its parse errors to stderr through console_bridge; we report one line.
  checkJointTree(urdf_path, m.urdf_xml);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(m.urdf_xml);
  if (!urdf)
    throw RobotModelError(Code::kMalformedUrdf,
                          urdf_path + ": not a valid URDF (urdfdom could not parse it)");
  m.base_link = y.str("base_link");
  m.tip_link = y.str("tip_link");
  const std::vector<urdf::LinkConstSharedPtr> chain = armChain(*urdf, m);
  readPlacementAndGripper(y, &m);
  const std::map<std::string, int> index = readLinkTree(urdf->getLink(m.base_link), &m);
  readArmJoints(chain, index, &m);
  markGripperAndHand(index, &m);
  readHomeAndAllowedCollisions(y, &m);
  return m;
}

RobotModel loadRobotModel(const std::string& robots_dir, const std::string& name) {
  const fs::path dir = fs::path(robots_dir) / name;
  std::error_code ec;
  if (name.empty() || name.find('/') != std::string::npos || !fs::is_directory(dir, ec)) {
    std::string known;
    for (const auto& r : listRobots(robots_dir)) known += (known.empty() ? "" : ", ") + r;
    throw RobotModelError(Code::kUnknownRobot, dir.string() + ": unknown robot '" + name +
                                                   "' (known: " + (known.empty() ? "none" : known) +
                                                   ")");
  }
  return loadRobotModelFiles(name, (dir / "robot.urdf").string(), (dir / "robot.yaml").string());
}

std::vector<std::string> listRobots(const std::string& robots_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(robots_dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(robots_dir, ec))
    if (fs::is_regular_file(e.path() / "robot.urdf", ec) &&
        fs::is_regular_file(e.path() / "robot.yaml", ec))
      out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace planning
}  // namespace haf_grasp
