#!/usr/bin/python3
"""A rospy node publishing COUNT test images at 20 Hz once someone subscribes.
Frame k is WxH, pixel (r, c, ch) = (7k + 3r + 5c + 11ch) mod 256 in BGR order, header.seq k,
stamp 1700000000 + 0.05 k.
Usage: pub_images.py TOPIC ENCODING COUNT    ENCODING: mono8 bgr8 rgb8 png 16UC1
"""
import sys
import time

import numpy as np
import rospy
from sensor_msgs.msg import CompressedImage, Image

topic, encoding, count = sys.argv[1], sys.argv[2], int(sys.argv[3])
W, H = 40, 30


def pattern(k, channels):
    r, c, ch = np.meshgrid(np.arange(H), np.arange(W), np.arange(channels), indexing="ij")
    return ((7 * k + 3 * r + 5 * c + 11 * ch) % 256).astype(np.uint8)


rospy.init_node("yolotag_test_camera", anonymous=True, disable_signals=True)
compressed = encoding == "png"
pub = rospy.Publisher(topic, CompressedImage if compressed else Image, queue_size=100)
deadline = time.time() + 30
while pub.get_num_connections() == 0 and time.time() < deadline:
    time.sleep(0.02)
if pub.get_num_connections() == 0:
    print("nobody subscribed", flush=True)
    sys.exit(1)
for k in range(count):
    stamp = rospy.Time(1700000000, int(round(0.05 * k * 1e9)))
    if compressed:
        import cv2
        m = CompressedImage()
        m.format = "bgr8; png compressed bgr8"
        m.data = cv2.imencode(".png", pattern(k, 3))[1].tobytes()
    else:
        m = Image()
        m.encoding, m.width, m.height = encoding, W, H
        if encoding == "mono8":
            data = pattern(k, 1)
        elif encoding == "rgb8":
            data = pattern(k, 3)[:, :, ::-1].copy()  # store RGB: the subscriber must swap back
        elif encoding == "16UC1":
            data = pattern(k, 2)
        else:
            data = pattern(k, 3)
        m.step = W * data.shape[2]
        m.data = data.tobytes()
    m.header.seq, m.header.stamp, m.header.frame_id = k, stamp, "camera_optical"
    pub.publish(m)
    time.sleep(0.05)
print("published", count, flush=True)
time.sleep(0.5)
rospy.signal_shutdown("done")
