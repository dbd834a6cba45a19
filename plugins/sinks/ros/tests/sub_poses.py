#!/usr/bin/python3
"""A rospy node that listens to the ros sink and prints what it receives, one line each:
  pose <seq> <stamp> <frame> <x> <y> <z> <qw> <qx> <qy> <qz>
  odom <stamp> <frame> <child> <x> <cov[0]> <cov[7]> <cov[35]> <cov[1]>
  tf <stamp> <parent> <child> <x> <y> <z> <qw>
  image <seq> <encoding> <width> <height> <green pixels>
(header.seq is roscpp's own publish counter, so frames are told apart by their stamps.)
It exits 0 once it has `count` poses, odometries and transforms (and `images` images), 1
after `timeout` seconds.
Usage: sub_poses.py COUNT IMAGES TIMEOUT [SAVE_PNG]
"""
import sys
import threading

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage

count, images, timeout = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
save = sys.argv[4] if len(sys.argv) > 4 else None
got = {"pose": 0, "odom": 0, "tf": 0, "image": 0}
done = threading.Event()
lock = threading.Lock()


def stamp(h):
    return "%d.%09d" % (h.stamp.secs, h.stamp.nsecs)


def seen(kind, line):
    with lock:
        print(line, flush=True)
        got[kind] += 1
        if min(got["pose"], got["odom"], got["tf"]) >= count and got["image"] >= images:
            done.set()


def on_pose(m):
    p, q = m.pose.position, m.pose.orientation
    seen("pose", "pose %d %s %s %r %r %r %r %r %r %r" % (m.header.seq, stamp(m.header), m.header.frame_id,
                                                        p.x, p.y, p.z, q.w, q.x, q.y, q.z))


def on_odom(m):
    c = m.pose.covariance
    seen("odom", "odom %s %s %s %r %r %r %r %r" % (stamp(m.header), m.header.frame_id, m.child_frame_id,
                                                   m.pose.pose.position.x, c[0], c[7], c[35], c[1]))


def on_tf(m):
    for t in m.transforms:
        tr = t.transform
        seen("tf", "tf %s %s %s %r %r %r %r" % (stamp(t.header), t.header.frame_id, t.child_frame_id,
                                               tr.translation.x, tr.translation.y, tr.translation.z,
                                               tr.rotation.w))


def on_image(m):
    data = bytearray(m.data)
    green = sum(1 for i in range(0, len(data) - 2, 3) if data[i] < 60 and data[i + 1] > 200 and data[i + 2] < 60)
    if save and got["image"] == 0:
        import numpy as np
        import cv2
        cv2.imwrite(save, np.frombuffer(bytes(data), np.uint8).reshape(m.height, m.width, 3))
    seen("image", "image %d %s %d %d %d" % (m.header.seq, m.encoding, m.width, m.height, green))


rospy.init_node("yolotag_test_listener", anonymous=True, disable_signals=True)
rospy.Subscriber("/yolotag/pose", PoseStamped, on_pose, queue_size=100)
rospy.Subscriber("/yolotag/odom", Odometry, on_odom, queue_size=100)
rospy.Subscriber("/tf", TFMessage, on_tf, queue_size=100)
if images:
    rospy.Subscriber("/yolotag/image", Image, on_image, queue_size=100)
ok = done.wait(timeout)
print("counts", got, flush=True)
rospy.signal_shutdown("done")
sys.exit(0 if ok else 1)
