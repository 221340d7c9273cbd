"""The part of actionlib's SimpleActionClient the node tests use, without its lost-result race.

SimpleActionClient.send_goal stores the new goal handle only after actionlib has published the
goal; a result that comes back before that (a goal aborted at once, on a loaded machine) reaches
SimpleActionClient's transition callback while it still tracks no goal, is dropped with "Got a
transition callback on a goal handle that we're not tracking", and wait_for_result waits
forever (seen under `make test-sanitize`). Here the goal handle's own state, which actionlib
updates whatever the callbacks do, is polled instead."""
import time

import actionlib
import rospy
from actionlib import CommState


class GoalClient:
    POLL_S = 0.02  # [s] how often wait_for_result looks at the goal's state

    def __init__(self, name, action_type):
        self.client = actionlib.ActionClient(name, action_type)
        self.gh = None

    def wait_for_server(self, timeout=rospy.Duration()):
        return self.client.wait_for_server(timeout)

    def send_goal(self, goal, feedback_cb=None):
        # The previous goal's handle is dropped: actionlib tracks goals through weak references.
        on_feedback = (lambda gh, fb: feedback_cb(fb)) if feedback_cb else None
        self.gh = self.client.send_goal(goal, feedback_cb=on_feedback)

    def wait_for_result(self, timeout=rospy.Duration()):
        """True once the goal is done; False after `timeout` (0 = no limit) or on shutdown."""
        limit = timeout.to_sec()
        deadline = time.monotonic() + limit
        while self.gh.get_comm_state() != CommState.DONE:
            if (limit > 0 and time.monotonic() > deadline) or rospy.is_shutdown():
                return False
            time.sleep(self.POLL_S)
        return True

    def get_state(self):
        return self.gh.get_goal_status()

    def get_result(self):
        return self.gh.get_result()

    def cancel_goal(self):
        self.gh.cancel()
