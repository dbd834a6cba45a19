#!/usr/bin/python3
"""Reads a bag written by the bag_record sink with ROS's own Python rosbag and prints what it
holds, one line per message, so that the C++ test can compare it with what it wrote:
  info <topic> <type> <count>
  pose <topic> <stamp> <x> <y> <z> <qw> <qx> <qy> <qz>
  image <topic> <stamp> <encoding> <width> <height> <sum of bytes>
  det <stamp> <id> <corner> <u> <v> <confidence>
"""
import sys

import rosbag

bag = rosbag.Bag(sys.argv[1])
info = bag.get_type_and_topic_info()
for topic, t in sorted(info.topics.items()):
    print("info", topic, t.msg_type, t.message_count)
for topic, msg, _ in bag.read_messages():
    stamp = "%d.%09d" % (msg.header.stamp.secs, msg.header.stamp.nsecs)
    kind = msg._type
    if kind == "geometry_msgs/PoseStamped":
        p, q = msg.pose.position, msg.pose.orientation
        print("pose", topic, stamp, repr(p.x), repr(p.y), repr(p.z), repr(q.w), repr(q.x), repr(q.y), repr(q.z))
    elif kind == "sensor_msgs/Image":
        print("image", topic, stamp, msg.encoding, msg.width, msg.height, sum(bytearray(msg.data)))
    elif kind == "sensor_msgs/CompressedImage":
        print("image", topic, stamp, msg.format.replace(" ", "_"), 0, 0, len(msg.data))
    elif kind == "sensor_msgs/PointCloud":
        ch = {c.name: c.values for c in msg.channels}
        for i, pt in enumerate(msg.points):
            print("det", stamp, int(ch["id"][i]), int(ch["corner"][i]), repr(pt.x), repr(pt.y), repr(ch["confidence"][i]))
bag.close()
