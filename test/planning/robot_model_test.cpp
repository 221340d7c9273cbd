// Robot loading: the three shipped robots, and the named errors for bad robot files.
#include "haf_grasp/planning/robot_model.hpp"
#include "../unit/test_util.hpp"
#include "haf_grasp/core/types.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace haf_grasp::planning;
using haf_grasp::test::scratchDir;
using haf_grasp::test::writeFile;

namespace {

RobotModelError::Code loadError(const std::string& dir, const std::string& name, std::string* msg) {
  try {
    loadRobotModel(dir, name);
  } catch (const RobotModelError& e) {
    *msg = e.what();
    return e.code();
  }
  ADD_FAILURE() << "no error loading " << name;
  return RobotModelError::Code::kUnknownRobot;
}

std::string copyRobot(const std::string& name, const std::string& as) {
  const std::string dir = scratchDir("haf_robot_model_test");
  std::filesystem::create_directories(dir + "/" + as);
  std::filesystem::copy_file(std::string(HAF_ROBOTS_DIR) + "/" + name + "/robot.urdf",
                             dir + "/" + as + "/robot.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(std::string(HAF_ROBOTS_DIR) + "/" + name + "/robot.yaml",
                             dir + "/" + as + "/robot.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  return dir;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(RobotModel, ShippedRobotsLoad) {
  EXPECT_EQ(listRobots(HAF_ROBOTS_DIR),
            (std::vector<std::string>{"kuka_lwr", "pr2", "schunk_lwa"}));
  for (const char* name : {"schunk_lwa", "pr2", "kuka_lwr"}) {
    SCOPED_TRACE(name);
    const RobotModel m = loadRobotModel(HAF_ROBOTS_DIR, name);
    EXPECT_EQ(m.dof(), 7);
    EXPECT_EQ(m.lower.size(), 7u);
    EXPECT_EQ(m.home.size(), 7u);
    EXPECT_EQ(m.gripper_joint_names.size(), 2u);
    for (int i = 0; i < 7; ++i) {
      EXPECT_LT(m.lower[i], m.upper[i]);
      EXPECT_GT(m.max_velocity[i], 0.0);
    }
    EXPECT_NEAR(m.approach_axis.dot(m.closing_axis), 0.0, 1e-9);
    // grasp frame: closing -> x, approach -> -z
    EXPECT_TRUE((m.graspFrameFromTcp() * m.closing_axis).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
    EXPECT_TRUE(
        (m.graspFrameFromTcp() * m.approach_axis).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
  }
  const RobotModel pr2 = loadRobotModel(HAF_ROBOTS_DIR, "pr2");
  EXPECT_EQ(pr2.arm_joint_names.front(), "l_shoulder_pan_joint");
  EXPECT_EQ(pr2.arm_joint_names.back(), "l_wrist_roll_joint");
  EXPECT_NEAR(pr2.max_opening_width, 0.09, 1e-12);
  EXPECT_NEAR(pr2.upper[1], 1.3963, 1e-9);        // shoulder lift
  EXPECT_NEAR(pr2.max_velocity[0], 2.088, 1e-9);  // shoulder pan
  EXPECT_NEAR(pr2.tip_from_tcp.translation().x(), 0.18, 1e-12);
  EXPECT_NEAR(loadRobotModel(HAF_ROBOTS_DIR, "schunk_lwa").max_opening_width, 0.10, 1e-12);
  // KUKA LWR 4+ A2 range +-120 deg
  EXPECT_NEAR(loadRobotModel(HAF_ROBOTS_DIR, "kuka_lwr").upper[1], 120.0 * haf_grasp::kPi / 180,
              1e-4);
}

TEST(RobotModel, UnknownRobotIsNamed) {
  std::string msg;
  EXPECT_EQ(loadError(HAF_ROBOTS_DIR, "baxter", &msg), RobotModelError::Code::kUnknownRobot);
  EXPECT_NE(msg.find("unknown robot 'baxter'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pr2"), std::string::npos) << msg;  // lists the known ones
  EXPECT_EQ(loadError("/nonexistent_dir", "pr2", &msg), RobotModelError::Code::kUnknownRobot);
}

TEST(RobotModel, MissingFileIsNamed) {
  const std::string dir = copyRobot("pr2", "no_yaml");
  std::filesystem::remove(dir + "/no_yaml/robot.yaml");
  std::string msg;
  EXPECT_EQ(loadError(dir, "no_yaml", &msg), RobotModelError::Code::kUnknownRobot);
  EXPECT_NE(msg.find("robot.yaml"), std::string::npos) << msg;
}

TEST(RobotModel, MalformedUrdfIsNamed) {
  const std::string dir = copyRobot("pr2", "bad_urdf");
  writeFile(dir + "/bad_urdf", "robot.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  std::string msg;
  EXPECT_EQ(loadError(dir, "bad_urdf", &msg), RobotModelError::Code::kMalformedUrdf);
  EXPECT_NE(msg.find(dir + "/bad_urdf/robot.urdf"), std::string::npos) << msg;

  // Well-formed XML, but the YAML's tip link does not exist in it.
  writeFile(
      dir + "/bad_urdf", "robot.urdf",
      "<robot name=\"x\"><link name=\"torso_lift_link\"/><link name=\"b\"/>"
      "<joint name=\"j\" type=\"revolute\"><parent link=\"torso_lift_link\"/><child link=\"b\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
      "effort=\"1\"/></joint></robot>");
  EXPECT_EQ(loadError(dir, "bad_urdf", &msg), RobotModelError::Code::kMalformedUrdf);
  EXPECT_NE(msg.find("l_wrist_roll_link"), std::string::npos) << msg;
}

TEST(RobotModel, BadYamlIsNamed) {
  const std::string dir = copyRobot("schunk_lwa", "bad_yaml");
  const std::string yaml = dir + "/bad_yaml/robot.yaml";
  const std::string good = readAll(yaml);
  std::string msg;

  writeFile(dir + "/bad_yaml", "robot.yaml", "base_link: [unclosed\n");
  EXPECT_EQ(loadError(dir, "bad_yaml", &msg), RobotModelError::Code::kBadYaml);
  EXPECT_NE(msg.find(yaml), std::string::npos) << msg;

  std::string no_home = good;
  no_home.replace(no_home.find("home:"), 5, "hime:");
  writeFile(dir + "/bad_yaml", "robot.yaml", no_home);
  EXPECT_EQ(loadError(dir, "bad_yaml", &msg), RobotModelError::Code::kBadYaml);
  EXPECT_NE(msg.find("home: missing"), std::string::npos) << msg;

  std::string short_home = good;
  short_home.replace(short_home.find("home: [0.0, "), 12, "home: [");
  writeFile(dir + "/bad_yaml", "robot.yaml", short_home);
  EXPECT_EQ(loadError(dir, "bad_yaml", &msg), RobotModelError::Code::kBadYaml);
  EXPECT_NE(msg.find("needs 7 numbers"), std::string::npos) << msg;

  std::string bad_axis = good;
  bad_axis.replace(bad_axis.find("closing_axis: [0, 1, 0]"), 23, "closing_axis: [0, 0, 1]");
  writeFile(dir + "/bad_yaml", "robot.yaml", bad_axis);
  EXPECT_EQ(loadError(dir, "bad_yaml", &msg), RobotModelError::Code::kBadYaml);
  EXPECT_NE(msg.find("perpendicular"), std::string::npos) << msg;
}

// Parent cycles and links with two parent joints: urdfdom accepts some (then our walk looped
// or recursed without end) and leaks the reference cycle they make in every case (both found by
// the fuzz harness); now a named error before urdfdom sees the file (under make test-sanitize,
// LeakSanitizer checks this test).
TEST(RobotModel, ParentCyclesAndTwoParentsAreMalformed) {
  const std::string dir = copyRobot("pr2", "cycle");
  auto joint = [](const std::string& name, const std::string& parent, const std::string& child) {
    return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
           "\"/><child link=\"" + child +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
           "effort=\"1\"/></joint>";
  };
  auto urdf = [](const std::string& links, const std::string& joints) {
    return "<robot name=\"x\">" + links + joints + "</robot>";
  };
  const std::string base = "<link name=\"torso_lift_link\"/>",
                    tip = "<link name=\"l_wrist_roll_link\"/>";
  const std::string ab = "<link name=\"a\"/><link name=\"b\"/>";
  struct Case {
    std::string what, urdf, expect;
  };
  const Case cases[] = {
      {"cycle above the tip",
       urdf(base + ab + tip,
            joint("j2", "a", "b") + joint("j3", "b", "a") + joint("j4", "b", "l_wrist_roll_link")),
       "form a cycle"},
      {"cycle beside the arm",
       urdf(base + ab + tip, joint("j1", "torso_lift_link", "l_wrist_roll_link") +
                                 joint("j3", "a", "b") + joint("j4", "b", "a")),
       "the parents of link 'a' form a cycle"},
      {"two parents",
       urdf(base + "<link name=\"a\"/>" + tip, joint("j1", "torso_lift_link", "l_wrist_roll_link") +
                                                   joint("j2", "torso_lift_link", "a") +
                                                   joint("j3", "l_wrist_roll_link", "a")),
       "link 'a' is the child of two joints ('j2' and 'j3')"},
      {"its own parent",
       urdf(base + "<link name=\"a\"/>" + tip,
            joint("j1", "torso_lift_link", "l_wrist_roll_link") + joint("j2", "a", "a")),
       "the parents of link 'a' form a cycle"},
      {"not XML", "<robot name=\"x\"><link name=\"a\"></robot", "not well-formed XML"},
  };
  for (const Case& c : cases) {
    writeFile(dir + "/cycle", "robot.urdf", c.urdf);
    std::string msg;
    EXPECT_EQ(loadError(dir, "cycle", &msg), RobotModelError::Code::kMalformedUrdf) << c.what;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": " << msg;
  }
}
