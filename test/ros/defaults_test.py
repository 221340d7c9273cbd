#!/usr/bin/python3
"""Node test (test/ros/defaults.test): grasp_server, approach_planner and robot_driver started
with no parameters at all (as `rosrun haf_grasp <node>`) serve on their documented defaults;
zero goal fields mean the server's parameters; negative max_time and empty clouds abort with a
message and the next goal succeeds; dynamic_reconfigure (Python client and `rosrun
dynamic_reconfigure dynparam`) changes the parameters of the next goal, not of a running one;
calc_grasps feedback during a full-profile search; pick_client with no parameters picks.
No timing assertions (only hang guards)."""
import json
import os
import subprocess
import sys
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import yaml
from actionlib_msgs.msg import GoalStatus
from sensor_msgs.msg import JointState, PointCloud2

from haf_grasp.cfg import ApproachPlannerConfig, GraspServerConfig
from haf_grasp.msg import (CalcGraspsAction, CalcGraspsGoal, CalcGraspsResult, PlanGraspAction,
                           PlanGraspGoal, PlanGraspResult)

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, 'scripts'))
from grasp_client import read_pcd_xyz, to_cloud  # noqa: E402  (the documented Python example)
sys.path.insert(0, HERE)
from goal_client import GoalClient  # noqa: E402  (SimpleActionClient without its lost-result race)

SCENE = os.path.join(SOURCE, 'data', 'demo', 'synthetic_scene.pcd')
GUARD = rospy.Duration(120.0)  # hang guard only
PR2_JOINT = 'l_shoulder_pan_joint'


_CLIENT = []


def first_client(cloud, frame='base_link', **fields):
    """The minimal 'first client': only cloud and grasp_frame (plus any extra fields)."""
    if not _CLIENT:  # one client per process (rospy's actionlib warns about several)
        _CLIENT.append(GoalClient('calc_grasps', CalcGraspsAction))
        _CLIENT[0].wait_for_server(rospy.Duration(60.0))
    client = _CLIENT[0]
    goal = CalcGraspsGoal(cloud=cloud, grasp_frame=frame, **fields)
    client.send_goal(goal)
    client.wait_for_result(GUARD)
    return client.get_state(), client.get_result()


def dynparam(*args):
    """`rosrun dynamic_reconfigure dynparam ...` (Debian: /usr/lib/dynamic_reconfigure/dynparam)."""
    return subprocess.run(['rosrun', 'dynamic_reconfigure', 'dynparam'] + list(args),
                          capture_output=True, text=True, timeout=60)


class Defaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('defaults_test')
        cls.scene = to_cloud(read_pcd_xyz(SCENE), 'base_link')
        cls.table_scene = to_cloud(read_pcd_xyz(SCENE), 'table')
        cls.detect = GoalClient('calc_grasps', CalcGraspsAction)
        cls.plan = GoalClient('plan_grasp', PlanGraspAction)
        assert cls.detect.wait_for_server(rospy.Duration(60.0)), 'no calc_grasps server'
        assert cls.plan.wait_for_server(rospy.Duration(60.0)), 'no plan_grasp server'
        _CLIENT.append(cls.detect)
        cls.server_cfg = dynamic_reconfigure.client.Client('/grasp_server', timeout=30)
        cls.planner_cfg = dynamic_reconfigure.client.Client('/approach_planner', timeout=30)

    def detect_goal(self, goal):
        self.detect.send_goal(goal)
        self.assertTrue(self.detect.wait_for_result(GUARD), 'hang guard')
        return self.detect.get_state(), self.detect.get_result()

    def plan_goal(self, goal):
        self.plan.send_goal(goal)
        self.assertTrue(self.plan.wait_for_result(GUARD), 'hang guard')
        return self.plan.get_state(), self.plan.get_result()

    def table_grasps(self):
        state, r = self.detect_goal(CalcGraspsGoal(cloud=self.table_scene, grasp_frame='table'))
        self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)
        self.assertTrue(r.grasps)
        return r.grasps

    # ---- defaults ----
    def test_01_nodes_run_on_the_documented_defaults(self):
        c = self.server_cfg.get_configuration(timeout=30)
        self.assertEqual('base_link', c['base_frame'])
        self.assertEqual('', c['model_dir'])  # = the package's data/model
        self.assertEqual('top', c['profile'])
        self.assertEqual(10, c['max_grasps'])
        self.assertAlmostEqual(10.0, c['max_time'])
        self.assertAlmostEqual(0.02, c['min_center_height'])
        self.assertAlmostEqual(0.01, c['flat_object_height'])
        self.assertAlmostEqual(0.02, c['center_max_shift'])
        self.assertAlmostEqual(0.005, c['center_drop'])
        self.assertAlmostEqual(0.03, c['min_finger_reach'])
        self.assertAlmostEqual(2.5e-5, c['max_moment'], places=12)
        self.assertAlmostEqual(0.5, c['max_tilt_fraction'], places=12)
        self.assertAlmostEqual(-20.0, c['search_score_offset'])
        self.assertFalse(c['sensor_at_cloud_origin'])
        self.assertTrue(c['use_prefilter'])
        p = self.planner_cfg.get_configuration(timeout=30)
        self.assertEqual('schunk_lwa', p['robot'])
        self.assertEqual('table', p['table_frame'])
        self.assertAlmostEqual(10.0, p['max_time'])
        self.assertEqual('RRTConnect', p['ompl_planner'])
        js = rospy.wait_for_message('joint_states', JointState, timeout=30)
        self.assertIn('lwa_joint_1', js.name)  # robot_driver: schunk_lwa
        # The defaults are also on the parameter server (written by dynamic_reconfigure).
        self.assertEqual('base_link', rospy.get_param('/grasp_server/base_frame'))
        # config/haf_grasp.yaml and cfg/*.cfg document exactly the built-in defaults.
        with open(os.path.join(SOURCE, 'config', 'haf_grasp.yaml')) as f:
            documented = yaml.safe_load(f)
        for name, value in documented.items():
            if name == 'cloud_topic':  # not a dynamic parameter
                continue
            if isinstance(value, float):
                self.assertAlmostEqual(value, c[name], msg=name)
            else:
                self.assertEqual(value, c[name], name)
        for cfg, running in ((GraspServerConfig, c), (ApproachPlannerConfig, p)):
            for name, value in cfg.defaults.items():
                self.assertEqual(value, running[name], name)

    def test_02_first_client_gets_grasps(self):
        state, r = first_client(self.scene)
        self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)
        self.assertEqual(CalcGraspsResult.OK, r.status, r.message)
        self.assertEqual(10, len(r.grasps))  # ~max_grasps
        self.assertEqual(12, r.hypotheses_total)  # ~profile top
        self.assertEqual('base_link', r.grasps[0].pose.header.frame_id)

    def test_03_empty_cloud_aborts_then_next_goal_succeeds(self):
        state, r = first_client(PointCloud2(header=self.scene.header))
        self.assertEqual(GoalStatus.ABORTED, state)
        self.assertEqual(CalcGraspsResult.BAD_INPUT, r.status)
        self.assertEqual('the cloud is empty (no points)', r.message)
        state, r = first_client(self.scene)
        self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)
        self.assertTrue(r.grasps)

    def test_04_negative_max_time_aborts_then_next_goal_succeeds(self):
        state, r = first_client(self.scene, max_time=rospy.Duration(-1.0))
        self.assertEqual(GoalStatus.ABORTED, state)
        self.assertEqual(CalcGraspsResult.BAD_INPUT, r.status)
        self.assertIn('max_time must be >= 0 s', r.message)
        state, r = first_client(self.scene)
        self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)

    # ---- dynamic_reconfigure ----
    def test_05_reconfigure_changes_the_next_goal(self):
        try:
            self.server_cfg.update_configuration({'max_grasps': 3})
            state, r = first_client(self.scene)
            self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)
            self.assertEqual(3, len(r.grasps))
            self.server_cfg.update_configuration({'quality_threshold': 1.0})
            state, r = first_client(self.scene)
            self.assertEqual(CalcGraspsResult.THRESHOLD_REACHED, r.status, r.message)
            self.assertLess(r.hypotheses_done, r.hypotheses_total)
            # A goal's own non-zero field still wins; negative = off for this goal.
            state, r = first_client(self.scene, quality_threshold=-1.0, max_grasps=5)
            self.assertEqual(CalcGraspsResult.OK, r.status, r.message)
            self.assertEqual(5, len(r.grasps))
            # An invalid value is refused: the old one stays.
            c = self.server_cfg.update_configuration({'profile': 'sideways'})
            self.assertEqual('top', c['profile'])
        finally:
            self.server_cfg.update_configuration({'max_grasps': 10, 'quality_threshold': 0.0, 'profile': 'top'})
        state, r = first_client(self.scene)
        self.assertEqual(10, len(r.grasps))

    def test_06_dynparam_command_line(self):
        out = dynparam('set', '/grasp_server', 'max_grasps', '2')
        self.assertEqual(0, out.returncode, out.stdout + out.stderr)
        try:
            got = dynparam('get', '/grasp_server')
            self.assertEqual(0, got.returncode, got.stdout + got.stderr)
            self.assertIn("'max_grasps': 2", got.stdout)
            state, r = first_client(self.scene)
            self.assertEqual(2, len(r.grasps))
        finally:
            self.server_cfg.update_configuration({'max_grasps': 10})

    def test_07_reconfigure_during_a_goal_applies_to_the_next(self):
        started = threading.Event()

        def feedback(f):
            if f.hypotheses_done > 0:
                started.set()

        goal = CalcGraspsGoal(cloud=self.scene, grasp_frame='base_link', profile='full')
        self.detect.send_goal(goal, feedback_cb=feedback)
        try:
            self.assertTrue(started.wait(60.0), 'no feedback from the running goal (hang guard)')
            self.server_cfg.update_configuration({'max_grasps': 1})
            self.assertTrue(self.detect.wait_for_result(GUARD), 'hang guard')
            r = self.detect.get_result()
            self.assertEqual(GoalStatus.SUCCEEDED, self.detect.get_state(), r.message)
            self.assertEqual(10, len(r.grasps), 'the running goal keeps the parameters it started with')
            state, r = first_client(self.scene)
            self.assertEqual(1, len(r.grasps), 'the next goal uses the new value')
        finally:
            self.server_cfg.update_configuration({'max_grasps': 10})

    # ---- feedback ----
    def test_08_feedback_during_a_full_profile_search(self):
        fbs = []
        goal = CalcGraspsGoal(cloud=self.scene, grasp_frame='base_link', profile='full')
        self.detect.send_goal(goal, feedback_cb=lambda f: fbs.append(f))
        self.assertTrue(self.detect.wait_for_result(GUARD))
        r = self.detect.get_result()
        self.assertEqual(GoalStatus.SUCCEEDED, self.detect.get_state(), r.message)
        rospy.sleep(0.3)  # feedback and result travel on different topics
        progress = [f.progress for f in fbs]
        self.assertGreaterEqual(len([p for p in progress if 0.0 < p < 1.0]), 5, progress)
        self.assertEqual(sorted(progress), progress)
        self.assertEqual(len(set(progress)), len(progress), progress)
        done = [f.hypotheses_done for f in fbs]
        self.assertEqual(sorted(done), done)
        self.assertEqual(r.hypotheses_total, fbs[-1].hypotheses_total)
        self.assertEqual(r.hypotheses_done, fbs[-1].hypotheses_done)
        # during the search the best eq. 5 value only grows; the last message is the returned
        # best grasp's, which the final ranking (search_score_offset) and checks may put lower
        best = [f.best_score for f in fbs]
        self.assertEqual(sorted(best[:-1]), best[:-1])
        self.assertAlmostEqual(r.grasps[0].score, best[-1], places=4)

    # ---- approach_planner, robot_driver ----
    def test_09_plan_with_only_grasps_and_cloud(self):
        grasps = self.table_grasps()
        state, r = self.plan_goal(PlanGraspGoal(grasps=grasps, cloud=self.table_scene))
        self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)
        self.assertEqual(PlanGraspResult.OK, r.status, r.message)
        js = rospy.wait_for_message('joint_states', JointState, timeout=30)
        for j in r.approach.joint_names:
            self.assertIn(j, js.name)  # planner and driver default to the same robot

    def test_10_plan_bad_goals_abort_then_next_succeeds(self):
        grasps = self.table_grasps()
        state, r = self.plan_goal(PlanGraspGoal(grasps=grasps, cloud=self.table_scene,
                                                max_time=rospy.Duration(-1.0)))
        self.assertEqual(GoalStatus.ABORTED, state)
        self.assertEqual(PlanGraspResult.INVALID_INPUT, r.status)
        self.assertIn('max_time must be >= 0 s', r.message)
        state, r = self.plan_goal(PlanGraspGoal(grasps=grasps, cloud=PointCloud2(header=self.table_scene.header)))
        self.assertEqual(GoalStatus.ABORTED, state)
        self.assertEqual(PlanGraspResult.EMPTY_CLOUD, r.status, r.message)
        self.assertEqual('the cloud is empty (no points)', r.message)
        state, r = self.plan_goal(PlanGraspGoal(grasps=grasps, cloud=self.table_scene))
        self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)

    def test_11_planner_reconfigure_changes_the_robot_of_the_next_goal(self):
        grasps = self.table_grasps()
        out = dynparam('set', '/approach_planner', 'robot', 'pr2')
        self.assertEqual(0, out.returncode, out.stdout + out.stderr)
        try:
            state, r = self.plan_goal(PlanGraspGoal(grasps=grasps, cloud=self.table_scene))
            self.assertEqual(GoalStatus.SUCCEEDED, state, r.message)
            self.assertIn(PR2_JOINT, r.approach.joint_names)
            c = self.planner_cfg.update_configuration({'ompl_planner': 'NoSuchPlanner'})
            self.assertEqual('RRTConnect', c['ompl_planner'])
        finally:
            self.planner_cfg.update_configuration({'robot': 'schunk_lwa'})
        state, r = self.plan_goal(PlanGraspGoal(grasps=grasps, cloud=self.table_scene))
        self.assertNotIn(PR2_JOINT, r.approach.joint_names)

    # ---- pick_client ----
    def test_12_pick_client_without_parameters(self):
        out = subprocess.run(['rosrun', 'haf_grasp', 'pick_client', '__name:=pick_client_defaults'],
                             capture_output=True, text=True, timeout=300)
        self.assertEqual(0, out.returncode, out.stdout + out.stderr)
        summary = [line for line in out.stdout.splitlines() if line.startswith('{')][-1]
        j = json.loads(summary)
        self.assertEqual(0, j['exit_code'])
        self.assertTrue(j['cloud'].endswith('data/demo/synthetic_scene.pcd'))
        self.assertNotIn('File system loop', out.stdout + out.stderr)


if __name__ == '__main__':
    rostest.rosrun('haf_grasp', 'defaults_test', Defaults)
