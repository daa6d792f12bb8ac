#!/usr/bin/python3
"""Writes a legato-sim recording (DATASET: imu.csv, joints.csv, ground_truth.csv) as a ROS 1 bag
with the rosbag API, as a robot's drivers would have recorded it: sensor_msgs/Imu on /imu/data,
sensor_msgs/JointState on /joint_states with the joints by name (LEG_JOINT of the config, in a
scrambled order, beside an arm joint that is no leg's), geometry_msgs/PoseStamped of the base on
/vicon/base and the same pose on /tf, and a geometry_msgs/WrenchStamped per foot.

  write_sim_bag.py DATASET CONFIG OUT.bag [--bad]

--bad adds, after the clean messages of each stream, one NaN IMU sample, one IMU sample whose
stamp goes back, a JointState that lacks a leg joint, and a truth pose with a zero quaternion.
"""
import csv
import sys

import genpy
import rosbag
import yaml
from geometry_msgs.msg import PoseStamped, TransformStamped, WrenchStamped
from sensor_msgs.msg import Imu, JointState
from tf2_msgs.msg import TFMessage


def stamp(ns):
    return genpy.Time(secs=ns // 1_000_000_000, nsecs=ns % 1_000_000_000)


def main(dataset, config, out, bad):
    with open(config, encoding="utf-8") as f:
        robot = yaml.safe_load(f)["robot"]
    legs = [(leg["name"], [j["name"] for j in leg["joints"]]) for leg in robot["legs"]]
    with rosbag.Bag(out, "w") as bag:
        last = 0
        with open(f"{dataset}/imu.csv", encoding="utf-8") as f:
            r = csv.reader(f)
            next(r)
            for row in r:
                ns = int(row[0])
                m = Imu()
                m.header.stamp = stamp(ns)
                m.header.frame_id = "imu"
                m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = \
                    (float(v) for v in row[1:4])
                m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = \
                    (float(v) for v in row[4:7])
                bag.write("/imu/data", m, stamp(ns))
                last = ns
        if bad:
            m = Imu()
            m.header.stamp = stamp(last + 1_000_000)
            m.angular_velocity.x = float("nan")
            bag.write("/imu/data", m, stamp(last + 1_000_000))
            m = Imu()
            m.header.stamp = stamp(last - 5_000_000)
            m.linear_acceleration.z = 9.8
            bag.write("/imu/data", m, stamp(last + 2_000_000))
        with open(f"{dataset}/joints.csv", encoding="utf-8") as f:
            r = csv.reader(f)
            header = next(r)
            col = {h: i for i, h in enumerate(header)}
            names = [f"{leg}_{j}" for leg, js in legs for j in js]
            order = list(reversed(names)) + ["l_shoulder_pitch"]  # scrambled, and an arm joint
            for row in r:
                ns = int(row[0])
                m = JointState()
                m.header.stamp = stamp(ns)
                m.name = order
                pos, vel, eff = [], [], []
                for n in order:
                    if n == "l_shoulder_pitch":
                        pos.append(0.3), vel.append(0.0), eff.append(1.0)
                        continue
                    leg, j = n.split("_", 1)
                    idx = [js for lg, js in legs if lg == leg][0].index(j)
                    base = f"{leg}_{idx}"
                    pos.append(float(row[col[base + "_q"]]))
                    vel.append(float(row[col[base + "_qd"]]))
                    eff.append(float(row[col[base + "_tau"]]))
                m.position, m.velocity, m.effort = pos, vel, eff
                bag.write("/joint_states", m, stamp(ns))
                last = ns
        if bad:
            m = JointState()
            m.header.stamp = stamp(last + 1_000_000)
            m.name = order[1:]
            m.position = m.velocity = m.effort = [0.0] * len(m.name)
            bag.write("/joint_states", m, stamp(last + 1_000_000))
        with open(f"{dataset}/ground_truth.csv", encoding="utf-8") as f:
            r = csv.reader(f)
            next(r)
            for k, row in enumerate(r):
                ns = int(row[0])
                p = PoseStamped()
                p.header.stamp = stamp(ns)
                p.header.frame_id = "world"
                p.pose.position.x, p.pose.position.y, p.pose.position.z = \
                    (float(v) for v in row[1:4])
                q = p.pose.orientation
                q.w, q.x, q.y, q.z = (float(v) for v in row[4:8])
                bag.write("/vicon/base", p, stamp(ns))
                if k % 10 == 0:
                    t = TransformStamped()
                    t.header = p.header
                    t.child_frame_id = "base_link"
                    t.transform.translation.x = p.pose.position.x
                    t.transform.translation.y = p.pose.position.y
                    t.transform.translation.z = p.pose.position.z
                    t.transform.rotation = p.pose.orientation
                    other = TransformStamped()
                    other.header = p.header
                    other.child_frame_id = "camera"
                    other.transform.rotation.w = 1.0
                    bag.write("/tf", TFMessage(transforms=[other, t]), stamp(ns))
                    for leg, _ in legs:
                        w = WrenchStamped()
                        w.header.stamp = stamp(ns)
                        w.wrench.force.z = 100.0 + k * 1e-3
                        bag.write(f"/{leg.lower()}_foot/wrench", w, stamp(ns))
                last = ns
        if bad:
            p = PoseStamped()
            p.header.stamp = stamp(last + 1_000_000)
            bag.write("/vicon/base", p, stamp(last + 1_000_000))


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--bad"]
    if len(args) != 3:
        sys.exit(__doc__)
    main(*args, bad="--bad" in sys.argv)
