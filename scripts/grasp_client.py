#!/usr/bin/env python3
"""Python client example for haf_grasp's calc_grasps action.

Sends one PCD file (x/y/z, ascii or binary) or one message from a cloud topic to the
grasp_server and prints the grasps.

  rosrun haf_grasp grasp_client.py --pcd scene.pcd --frame base_link
  rosrun haf_grasp grasp_client.py --topic /camera/depth/points --grasp-frame base_link
  rosrun haf_grasp grasp_client.py --topic /cam1/depth/points --additional-topic /cam2/depth/points

Further views (--additional-pcd with --additional-frame, --additional-topic; repeatable) go into
the goal's additional_clouds: the server transforms each into the grasp frame and fuses them.
"""
import argparse
import struct
import sys

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from sensor_msgs.msg import PointCloud2, PointField

from haf_grasp.msg import CalcGraspsAction, CalcGraspsGoal, CalcGraspsResult


def read_pcd_xyz(path):
    """x, y, z of an uncompressed PCD (ascii or binary, float32 fields)."""
    with open(path, 'rb') as f:
        header = {}
        while True:
            line = f.readline()
            if not line:
                raise ValueError('%s: no DATA line' % path)
            words = line.decode('ascii', 'replace').split()
            if not words or words[0].startswith('#'):
                continue
            header[words[0]] = words[1:]
            if words[0] == 'DATA':
                break
        fields, sizes, types = header['FIELDS'], [int(s) for s in header['SIZE']], header['TYPE']
        counts = [int(c) for c in header.get('COUNT', ['1'] * len(fields))]
        n = int(header['POINTS'][0])
        idx = [fields.index(k) for k in 'xyz']
        if any(sizes[i] != 4 or types[i] != 'F' or counts[i] != 1 for i in idx):
            raise ValueError('%s: x/y/z must be single float32 fields' % path)
        mode = header['DATA'][0]
        pts = []
        if mode == 'ascii':
            cols = [sum(counts[:i]) for i in idx]
            for line in f.read().decode('ascii').splitlines():
                v = line.split()
                if len(v) >= len(fields):
                    pts.append(tuple(float(v[c]) for c in cols))
        elif mode == 'binary':
            step = sum(s * c for s, c in zip(sizes, counts))
            offs = [sum(sizes[j] * counts[j] for j in range(i)) for i in idx]
            data = f.read(n * step)
            for k in range(n):
                base = k * step
                pts.append(tuple(struct.unpack_from('<f', data, base + o)[0] for o in offs))
        else:
            raise ValueError('%s: DATA %s not supported by this example (use grasp_client)' % (path, mode))
    return pts


def to_cloud(points, frame):
    msg = PointCloud2()
    msg.header.frame_id = frame
    msg.height, msg.width = 1, len(points)
    msg.fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                  for i, n in enumerate('xyz')]
    msg.is_bigendian, msg.point_step = False, 12
    msg.row_step = 12 * len(points)
    msg.is_dense = False
    msg.data = b''.join(struct.pack('<fff', *p) for p in points)
    return msg


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument('--pcd', help='PCD file')
    src.add_argument('--topic', help='PointCloud2 topic (one message is used)')
    ap.add_argument('--frame', default='base_link', help='frame of the PCD points')
    ap.add_argument('--grasp-frame', default='', help='grasp frame (empty: server base_frame)')
    ap.add_argument('--fit-table', action='store_true', help='estimate the table plane instead of tf')
    ap.add_argument('--profile', default='', choices=['', 'top', 'full'], help="empty: server's ~profile")
    ap.add_argument('--max-grasps', type=int, default=0, help="0: server's ~max_grasps")
    ap.add_argument('--max-time', type=float, default=0.0, help="[s]; 0: server's ~max_time")
    ap.add_argument('--additional-pcd', action='append', default=[], metavar='PCD',
                    help='a further view (repeatable)')
    ap.add_argument('--additional-frame', action='append', default=[], metavar='FRAME',
                    help='frame of the n-th --additional-pcd (default: --frame)')
    ap.add_argument('--additional-topic', action='append', default=[], metavar='TOPIC',
                    help='a further view: one message of this topic (repeatable)')
    args = ap.parse_args(rospy.myargv()[1:])
    if len(args.additional_frame) > len(args.additional_pcd):
        ap.error('more --additional-frame than --additional-pcd')

    rospy.init_node('grasp_client_py', anonymous=True)
    if args.pcd:
        cloud = to_cloud(read_pcd_xyz(args.pcd), args.frame)
    else:
        cloud = rospy.wait_for_message(args.topic, PointCloud2, timeout=10.0)
    frames = args.additional_frame + [args.frame] * (len(args.additional_pcd) - len(args.additional_frame))
    additional = [to_cloud(read_pcd_xyz(p), f) for p, f in zip(args.additional_pcd, frames)]
    additional += [rospy.wait_for_message(t, PointCloud2, timeout=10.0) for t in args.additional_topic]

    client = actionlib.SimpleActionClient('calc_grasps', CalcGraspsAction)
    if not client.wait_for_server(rospy.Duration(10.0)):
        sys.exit('no calc_grasps action server')
    goal = CalcGraspsGoal(cloud=cloud, grasp_frame=args.grasp_frame, fit_table=args.fit_table,
                          profile=args.profile, max_grasps=args.max_grasps,
                          max_time=rospy.Duration(args.max_time), additional_clouds=additional)
    client.send_goal(goal)
    if not client.wait_for_result(rospy.Duration(args.max_time + 60.0 if args.max_time > 0 else 600.0)):
        client.cancel_goal()
        sys.exit('no result')
    result = client.get_result()
    states = {v: k for k, v in vars(GoalStatus).items() if k.isupper() and isinstance(v, int)}
    print('state %s, status %d: %s' % (states.get(client.get_state(), '?'), result.status,
                                       result.message))
    for i, g in enumerate(result.grasps):
        c = g.center
        print('%d: score %.2f  center (%.3f, %.3f, %.3f) m in %s  roll %.1f deg  tilt %.1f deg  '
              'opening %.3f m' % (i, g.score, c.x, c.y, c.z, g.pose.header.frame_id,
                                  g.roll * 57.29578, g.tilt * 57.29578, g.opening_width))
    return 0 if result.status in (CalcGraspsResult.OK, CalcGraspsResult.THRESHOLD_REACHED,
                                  CalcGraspsResult.TIMEOUT) and result.grasps else 1


if __name__ == '__main__':
    sys.exit(main())
