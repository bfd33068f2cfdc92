#!/usr/bin/python3
"""The demo's mobile manipulator (docs/frame_graph.md): a base driving a curve
(mobile_base.tum, 101 poses over 10 s), a UR5 on it moving its six joints (arm_joints.csv,
101 rows), a LiDAR on its wrist; manipulator.json ties them together, lidar_times.csv
holds times to look the LiDAR up at. Run: /usr/bin/python3 make_manipulator.py"""
import numpy as np
from scipy.spatial.transform import Rotation

t = np.linspace(0.0, 10.0, 101)
yaw = 0.25 * t + 0.3 * np.sin(0.5 * t)
with open("mobile_base.tum", "w") as f:
    f.write("# timestamp tx ty tz qx qy qz qw: the mobile base in the world\n")
    for ti, y in zip(t, yaw):
        x, yy = 3.0 * np.sin(0.2 * ti), 2.0 * (1 - np.cos(0.2 * ti))
        q = Rotation.from_euler("z", y).as_quat()
        f.write(f"{ti:.3f} {x:.9f} {yy:.9f} 0 {q[0]:.12f} {q[1]:.12f} {q[2]:.12f} {q[3]:.12f}\n")
joints = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
          "wrist_3_joint"]
with open("arm_joints.csv", "w") as f:
    f.write("t," + ",".join(joints) + "\n")
    for ti in t:
        q = [0.8 * np.sin(0.3 * ti), -1.2 + 0.3 * np.sin(0.5 * ti), 1.4 - 0.4 * np.cos(0.4 * ti),
             -1.5 + 0.2 * np.sin(0.7 * ti), -1.57, 0.5 * ti]
        f.write(f"{ti:.3f}," + ",".join(f"{v:.9f}" for v in q) + "\n")
with open("lidar_times.csv", "w") as f:
    f.write("t\n")
    for ti in np.linspace(0.5, 9.5, 10):
        f.write(f"{ti:.2f}\n")
