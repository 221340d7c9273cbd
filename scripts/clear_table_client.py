#!/usr/bin/python3
"""Client of the clear_table action (doc/task.md): sends clear-table goals and prints the result.

One task on the world as it is (what launch/clear_table.launch runs):
    rosrun haf_grasp clear_table_client.py --robot pr2
Trials like the paper's Tables 7 and 8: for each round, sim_world/reset builds a new scene
(seed = --seed + round, --count objects), then one task; a summary table at the end:
    rosrun haf_grasp clear_table_client.py --robot pr2 --rounds 10 --count 5 --json out.json
Private parameters (~mode, ~robot, ~max_attempts, ~max_consecutive_failures, ~known_objects, ~rounds, ~count, ~seed) are
used when the option is not given. Exit status: 0 done, 1 a goal did not end, 2 bad usage.
"""
import argparse
import json
import sys

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

from haf_grasp.msg import ClearTableAction, ClearTableAttempt, ClearTableGoal
from haf_grasp.srv import ResetWorld

OUTCOMES = {getattr(ClearTableAttempt, n): n[len('OUTCOME_'):].lower()
            for n in dir(ClearTableAttempt) if n.startswith('OUTCOME_')}


def record_dict(a):
    return {'index': a.index, 'outcome': a.outcome_name, 'message': a.message,
            'grasps_detected': a.grasps_detected, 'plan_status': a.plan_status,
            'grasp_center': [a.grasp.center.x, a.grasp.center.y, a.grasp.center.z],
            'width_closed': a.width_closed, 'width_lifted': a.width_lifted,
            'detection_time': a.detection_time, 'planning_time': a.planning_time,
            'execution_time': a.execution_time, 'objects_left': a.objects_left}


def run_task(client, goal, timeout):
    client.send_goal(goal)
    if not client.wait_for_result(rospy.Duration(timeout)):
        client.cancel_goal()
        return None
    r = client.get_result()
    return {'state': GoalStatus.to_string(client.get_state()) if hasattr(GoalStatus, 'to_string')
            else client.get_state(), 'stop_reason': r.stop_name, 'message': r.message,
            'attempts': r.attempts, 'successes': r.successes,
            'objects_removed': r.objects_removed, 'objects_left': r.objects_left,
            'records': [record_dict(a) for a in r.records]}


def summarise(rounds):
    """Totals over rounds: attempts, successes, removed, placed, failures by cause, mean times."""
    s = {'rounds': len(rounds), 'attempts': 0, 'successes': 0, 'removed': 0, 'placed': 0,
         'stop_reasons': {}, 'outcomes': {name: 0 for name in OUTCOMES.values()},
         'mean_detection_time': 0.0, 'mean_planning_time': 0.0, 'mean_execution_time': 0.0}
    times = {'detection_time': [], 'planning_time': [], 'execution_time': []}
    for r in rounds:
        s['attempts'] += r['attempts']
        s['successes'] += r['successes']
        s['removed'] += r['objects_removed']
        s['placed'] += r.get('placed', 0)
        s['stop_reasons'][r['stop_reason']] = s['stop_reasons'].get(r['stop_reason'], 0) + 1
        for a in r['records']:
            s['outcomes'][a['outcome']] = s['outcomes'].get(a['outcome'], 0) + 1
            for k in times:
                if a[k] > 0:
                    times[k].append(a[k])
    for k, v in times.items():
        s['mean_' + k] = sum(v) / len(v) if v else 0.0
    return s


def markdown(robot, mode, s):
    o = s['outcomes']
    return ('| robot | mode | rounds | attempts | successes | removed / placed | no grasp | no plan | '
            'approach collision | empty | slipped | exec. error | detection [s] | planning [s] | '
            'execution [s] |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
            '| %s | %s | %d | %d | %d | %d / %d | %d | %d | %d | %d | %d | %d | %.2f | %.2f | %.2f |'
            % (robot, mode, s['rounds'], s['attempts'], s['successes'], s['removed'], s['placed'],
               o['no_grasp'], o['no_plan'], o['approach_collision'], o['empty'], o['slipped'],
               o['execution_error'], s['mean_detection_time'], s['mean_planning_time'],
               s['mean_execution_time']))


def main():
    rospy.init_node('clear_table_client', anonymous=True)
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--mode', default=rospy.get_param('~mode', 'table'))
    p.add_argument('--robot', default=rospy.get_param('~robot', ''))
    p.add_argument('--max-attempts', type=int, default=rospy.get_param('~max_attempts', 0))
    p.add_argument('--max-consecutive-failures', type=int,
                   default=rospy.get_param('~max_consecutive_failures', 0))
    p.add_argument('--known-objects', action='store_true',
                   default=rospy.get_param('~known_objects', False))
    p.add_argument('--rounds', type=int, default=rospy.get_param('~rounds', 0),
                   help='0: one task on the world as it is; N: N rounds, each on a new scene')
    p.add_argument('--count', type=int, default=rospy.get_param('~count', 5))
    p.add_argument('--seed', type=int, default=rospy.get_param('~seed', 0))
    p.add_argument('--timeout', type=float, default=1800.0, help='[s] per task')
    p.add_argument('--json', default='', help='write all rounds and the summary here')
    args = p.parse_args(rospy.myargv()[1:])
    if args.rounds < 0 or args.count < 0:
        print('clear_table_client: --rounds and --count must be >= 0', file=sys.stderr)
        return 2
    client = actionlib.SimpleActionClient('clear_table', ClearTableAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        print('clear_table_client: no clear_table action server', file=sys.stderr)
        return 1
    goal = ClearTableGoal(mode=args.mode, robot=args.robot, max_attempts=args.max_attempts,
                          max_consecutive_failures=args.max_consecutive_failures,
                          known_objects=args.known_objects)
    rounds = []
    for r in range(max(1, args.rounds)):
        placed = -1
        if args.rounds > 0:
            rospy.wait_for_service('sim_world/reset', 60.0)
            res = rospy.ServiceProxy('sim_world/reset', ResetWorld)(
                count=args.count, seed=args.seed + r, scene_file='')
            if not res.success:
                print('clear_table_client: reset failed: ' + res.message, file=sys.stderr)
                return 1
            placed = res.objects
        result = run_task(client, goal, args.timeout)
        if result is None:
            print('clear_table_client: the task did not end in %.0f s' % args.timeout,
                  file=sys.stderr)
            return 1
        result['round'] = r
        result['seed'] = args.seed + r
        result['placed'] = placed if placed >= 0 else result['objects_removed'] + max(
            0, result['objects_left'])
        rounds.append(result)
        print(json.dumps({k: v for k, v in result.items() if k != 'records'}), flush=True)
    summary = summarise(rounds)
    table = markdown(args.robot or 'default', args.mode, summary)
    print(table, flush=True)
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'robot': args.robot, 'mode': args.mode, 'count': args.count,
                       'seed': args.seed, 'rounds': rounds, 'summary': summary,
                       'table': table}, f, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
