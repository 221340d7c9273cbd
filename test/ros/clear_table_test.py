#!/usr/bin/python3
"""Node tests of the clear-table task (test/ros/clear_table_*.test, doc/task.md): the whole
system (sim_world, grasp_server, approach_planner, robot_driver with the world backend,
clear_table) on a simulated world. ~case selects what is checked:
  clear     the robot clears a 3-object procedural pile: all removed, stop reason empty, within
            ~max_attempts attempts, one consistent record per attempt;
  basket    basket mode: every planned grasp lies inside the basket, none hits its walls;
  bad_goals an empty world: unknown robot / mode, another robot than robot_driver's and negative
            limits abort with a message, and the node keeps serving (the next goal ends at once
            with stop reason empty);
  preempt   a cancel stops the task between attempts with the counts so far; the arm is still.
No timing assertions (only hang guards)."""
import os
import sys
import threading
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from sensor_msgs.msg import JointState

from haf_grasp.msg import ClearTableAction, ClearTableAttempt, ClearTableGoal, ClearTableResult
from haf_grasp.srv import CaptureClouds

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from goal_client import GoalClient  # noqa: E402  (SimpleActionClient without its lost-result race)

TASK_TIMEOUT = 900.0  # [s] hang guard of one task


class ClearTableTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('clear_table_test')
        cls.client = GoalClient('clear_table', ClearTableAction)
        assert cls.client.wait_for_server(rospy.Duration(120.0)), 'no clear_table server'
        rospy.wait_for_service('sim_world/capture', 120.0)
        cls.robot = rospy.get_param('~robot', 'schunk_lwa')

    def run_goal(self, goal, feedback_cb=None):
        self.client.send_goal(goal, feedback_cb=feedback_cb)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(TASK_TIMEOUT)), 'task hangs')
        return self.client.get_state(), self.client.get_result()

    def check_records(self, r):
        self.assertEqual(len(r.records), r.attempts)
        self.assertEqual(sum(a.outcome == ClearTableAttempt.OUTCOME_SUCCESS for a in r.records),
                         r.successes)
        for i, a in enumerate(r.records):
            self.assertEqual(a.index, i)
            self.assertGreater(a.detection_time, 0.0)
            if a.plan_status == 0:  # planned and executed
                self.assertEqual(a.grasp.pose.header.frame_id, 'table')
                self.assertGreater(a.execution_time, 0.0)

    def test_case(self):
        getattr(self, 'case_' + rospy.get_param('~case'))()

    def case_clear(self):
        max_attempts = rospy.get_param('~max_attempts', 9)
        state, r = self.run_goal(ClearTableGoal(mode='table', robot=self.robot,
                                                max_attempts=max_attempts,
                                                max_consecutive_failures=max_attempts))
        summary = '; '.join('%s (%s)' % (a.outcome_name, a.message) for a in r.records)
        self.assertEqual(state, GoalStatus.SUCCEEDED, r.message)
        self.assertEqual(r.stop_reason, ClearTableResult.STOP_EMPTY, summary)
        self.assertEqual(r.objects_left, 0)
        self.assertEqual(r.objects_removed, 3)
        self.assertGreaterEqual(r.successes, 3)
        self.assertLessEqual(r.attempts, max_attempts)
        self.check_records(r)
        self.assertEqual(r.records[-1].objects_left, 0)

    def case_basket(self):
        half = 0.34 / 2 - 0.02  # ~basket_size minus ~basket_margin
        state, r = self.run_goal(ClearTableGoal(mode='basket', robot=self.robot, max_attempts=6,
                                                max_consecutive_failures=6))
        self.assertNotEqual(state, GoalStatus.ABORTED, r.message)
        self.check_records(r)
        planned = [a for a in r.records if a.plan_status == 0]
        self.assertGreater(len(planned), 0, 'no grasp was planned: nothing was checked')
        for a in planned:
            c = a.grasp.center
            self.assertLessEqual(abs(c.x), half + 1e-6, 'grasp outside the basket: %s' % a.message)
            self.assertLessEqual(abs(c.y), half + 1e-6, 'grasp outside the basket: %s' % a.message)
        for a in r.records:
            self.assertNotIn('obstacle', a.message, 'the hand hit a basket wall')

    def case_bad_goals(self):
        for goal, words in [
                (ClearTableGoal(robot='r2d2'), "unknown robot 'r2d2'"),
                (ClearTableGoal(robot=self.robot, max_attempts=-1),
                 'max_attempts must be > 0 (got -1)'),
                (ClearTableGoal(robot=self.robot, max_consecutive_failures=-2),
                 'max_consecutive_failures must be > 0 (got -2)'),
                (ClearTableGoal(mode='shelf'), "unknown mode 'shelf'"),
                (ClearTableGoal(robot='pr2' if self.robot != 'pr2' else 'kuka_lwr'),
                 'robot_driver does not drive robot'),
                (ClearTableGoal(mode='basket', basket_size=_vec(0.3, -0.1, 0.1)),
                 'basket_size must be three positive lengths')]:
            state, r = self.run_goal(goal)
            self.assertEqual(state, GoalStatus.ABORTED, words)
            self.assertIn(words, r.message)
            self.assertEqual(r.attempts, 0)
        # Still serving: an empty table ends at once.
        state, r = self.run_goal(ClearTableGoal(robot=self.robot))
        self.assertEqual(state, GoalStatus.SUCCEEDED, r.message)
        self.assertEqual(r.stop_reason, ClearTableResult.STOP_EMPTY)
        self.assertEqual(r.stop_name, 'empty')
        self.assertEqual(r.attempts, 0)
        self.assertEqual(len(r.records), 0)
        self.assertEqual(r.objects_left, 0)

    def case_preempt(self):
        feedback = []
        first = threading.Event()

        def on_feedback(fb):
            feedback.append(fb)
            first.set()

        self.client.send_goal(ClearTableGoal(robot=self.robot, max_attempts=10,
                                             max_consecutive_failures=10),
                              feedback_cb=on_feedback)
        self.assertTrue(first.wait(TASK_TIMEOUT), 'no feedback after the first attempt')
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(TASK_TIMEOUT)), 'task hangs')
        r = self.client.get_result()
        left = rospy.ServiceProxy('sim_world/capture', CaptureClouds)().objects_left
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, r.message)
        self.assertEqual(r.stop_reason, ClearTableResult.STOP_PREEMPTED)
        # Stopped between attempts: every attempt but possibly the last was reported before the
        # result (the last attempt's feedback and the result travel on different topics, and the
        # client drops feedback that arrives after the result).
        self.assertGreaterEqual(r.attempts, len(feedback))
        self.assertLessEqual(r.attempts, len(feedback) + 1)
        self.assertEqual(len(r.records), r.attempts)
        self.assertGreaterEqual(r.attempts, 1)
        self.assertLess(r.attempts, 10)
        self.assertEqual(r.objects_left, left)
        self.assertEqual(r.objects_removed + left, 3)
        js = rospy.wait_for_message('joint_states', JointState, 10.0)
        self.assertTrue(all(abs(v) < 1e-9 for v in js.velocity), 'the arm still moves')


def _vec(x, y, z):
    from geometry_msgs.msg import Vector3
    return Vector3(x, y, z)


if __name__ == '__main__':
    rostest.rosrun('haf_grasp', 'clear_table_test', ClearTableTest, sys.argv)
