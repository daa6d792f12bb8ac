#!/usr/bin/python3
"""legato-import: a robot's log into legato's dataset format (docs/dataset.md, docs/offline.md).

  legato-import csv --map MAP.yaml LOG.csv --out DIR
  legato-import bag BAG --out DIR --imu-topic T --joints-topic T [--config ROBOT.yaml]
                [--wrench-topic LEG=T ...] [--contact-topic LEG=T ...]
                [--truth-topic T [--truth-frame CHILD] [--truth-parent PARENT]]
  legato-import bag BAG --list

The dataset it writes (format_version 2) is what legato-estimate reads: dataset.yaml, imu.csv,
joints.csv, contacts.csv (foot forces or flags, when given), ground_truth.tum (when given).
Every number is written as the shortest text that reads back to the same double.

A bad row or message (malformed, NaN, a time that goes back) is refused with "file:line" or
"topic @ time" and counted; the import goes on. A map naming a column that is not in the log, a
missing topic or a topic of the wrong type stops it with exit 2 and a message. Exit codes: 0 done,
1 usage, 2 bad input (nothing usable written), 3 the log gave no IMU or joint samples.
ROS 1 bags are read with Debian's python3-rosbag (no ROS install, no master, no workspace).
"""
import argparse
import math
import os
import statistics
import sys

PROG = "legato-import"
FORMAT_VERSION = 2
MAX_PRINTED = 20


class ImportError_(Exception):
    """Input that cannot be imported at all: one line, exit 2."""


def fmt(v):
    """The shortest text that reads back to the same double (repr), or an int as it is."""
    if isinstance(v, int):
        return str(v)
    return repr(float(v))


class Refusals:
    """Refused rows and messages, by reason, with the first messages printed."""

    def __init__(self, quiet=False):
        self.counts = {}
        self.printed = 0
        self.quiet = quiet

    def add(self, reason, message):
        self.counts[reason] = self.counts.get(reason, 0) + 1
        self.printed += 1
        if self.quiet:
            return
        if self.printed <= MAX_PRINTED:
            print(f"{PROG}: refused: {message}", file=sys.stderr)
        elif self.printed == MAX_PRINTED + 1:
            print(f"{PROG}: further refusals are counted, not printed", file=sys.stderr)

    def total(self):
        return sum(self.counts.values())

    def text(self):
        if not self.counts:
            return "none"
        return ", ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))


class Stream:
    """One CSV stream of the dataset, written row by row; times must increase."""

    def __init__(self, path, header):
        self.path = path
        self.f = open(path, "w", encoding="utf-8")
        self.f.write(",".join(header) + "\n")
        self.width = len(header)
        self.last = None
        self.rows = 0
        self.times = []  # the first steps, for the rate

    def write(self, time_ns, values):
        assert len(values) + 1 == self.width
        self.f.write(str(time_ns) + "," + ",".join(fmt(v) for v in values) + "\n")
        if self.last is not None and len(self.times) < 2000:
            self.times.append(time_ns - self.last)
        self.last = time_ns
        self.rows += 1

    def rate_hz(self):
        if not self.times:
            return 0.0
        return 1e9 / statistics.median(self.times)

    def close(self):
        self.f.close()


class TumStream:
    def __init__(self, path):
        self.f = open(path, "w", encoding="utf-8")
        self.f.write("# timestamp tx ty tz qx qy qz qw\n")
        self.last = None
        self.rows = 0

    def write(self, time_ns, p, q):  # q: (w, x, y, z)
        # Seconds with nine decimals: the nanosecond time exactly.
        s, ns = divmod(time_ns, 1_000_000_000)
        self.f.write(f"{s}.{ns:09d} " + " ".join(fmt(v) for v in (*p, q[1], q[2], q[3], q[0]))
                     + "\n")
        self.last = time_ns
        self.rows += 1

    def close(self):
        self.f.close()


def finite(values):
    return all(math.isfinite(v) for v in values)


def quat_from_rpy(roll, pitch, yaw):
    """(w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def to_quat(kind, v):
    """(w, x, y, z) of an orientation read as rpy, wxyz or xyzw; None if it is not one."""
    if kind == "rpy":
        return quat_from_rpy(*v)
    if kind == "wxyz":
        return unit_quat(v)
    return unit_quat((v[3], v[0], v[1], v[2]))


def unit_quat(q):
    n = math.sqrt(sum(c * c for c in q))
    if not (n > 0.5 and n < 1.5):
        return None
    return tuple(c / n for c in q)


def write_dataset_yaml(out, description, source, imu, joints, contacts, truth, legs=None):
    with open(os.path.join(out, "dataset.yaml"), "w", encoding="utf-8") as f:
        f.write("# legato dataset (docs/dataset.md), written by legato-import\n")
        f.write(f"format_version: {FORMAT_VERSION}\n")
        f.write(f"description: {quote(description)}\n")
        f.write(f"source: {quote(source)}\n")
        f.write(f"imu_rate_hz: {imu.rate_hz():.6g}\n")
        f.write(f"joint_rate_hz: {joints.rate_hz():.6g}\n")
        if legs:
            f.write("legs: [" + ", ".join(legs) + "]\n")
        f.write(f"contacts: {'true' if contacts else 'false'}\n")
        f.write(f"ground_truth: {'ground_truth.tum' if truth else 'none'}\n")


def quote(s):
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def prepare_out(out):
    os.makedirs(out, exist_ok=True)
    for name in ("imu.csv", "joints.csv", "contacts.csv", "ground_truth.tum", "corrections.csv",
                 "orientation.csv"):
        p = os.path.join(out, name)
        if os.path.exists(p):
            os.remove(p)


def print_summary(out, imu, joints, contacts, truth, refusals, extra=()):
    print(f"{PROG}: wrote {out}")
    print(f"  imu.csv: {imu.rows} samples at {imu.rate_hz():.4g} Hz")
    print(f"  joints.csv: {joints.rows} samples at {joints.rate_hz():.4g} Hz, "
          f"{(joints.width - 1) // 1} columns")
    if contacts:
        print(f"  contacts.csv: {contacts.rows} rows")
    if truth:
        print(f"  ground_truth.tum: {truth.rows} poses")
    for line in extra:
        print(f"  {line}")
    print(f"  refused: {refusals.text()}")


# ------------------------------------------------------------------------------------------------
# YAML with line numbers (for the column map's errors)

def load_yaml_with_lines(path):
    """The document as Python data, and {key path tuple: 1-based line} for every node."""
    try:
        import yaml
    except ImportError:
        raise ImportError_("python3-yaml is missing (apt install python3-yaml)")
    try:
        with open(path, encoding="utf-8") as f:
            node = yaml.compose(f)
    except OSError as e:
        raise ImportError_(f"{path}: cannot read: {e.strerror}")
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        raise ImportError_(f"{path}{line}: YAML: {getattr(e, 'problem', e)}")
    lines = {}
    scalars = yaml.SafeLoader("")

    def convert(n, keypath):
        lines[keypath] = n.start_mark.line + 1
        if isinstance(n, yaml.MappingNode):
            out = {}
            for k, v in n.value:
                out[k.value] = convert(v, keypath + (k.value,))
                lines[keypath + (k.value,)] = k.start_mark.line + 1
            return out
        if isinstance(n, yaml.SequenceNode):
            return [convert(v, keypath + (i,)) for i, v in enumerate(n.value)]
        return scalars.construct_object(n, deep=True)

    if node is None:
        raise ImportError_(f"{path}: empty")
    return convert(node, ()), lines


class MapFile:
    """The column map with its line numbers, for errors that name the key."""

    def __init__(self, path):
        self.path = path
        self.data, self.lines = load_yaml_with_lines(path)
        if not isinstance(self.data, dict):
            raise ImportError_(f"{path}:1: expected a map with time, imu, joints, feet, truth")

    def where(self, *keys):
        line = self.lines.get(tuple(keys), 0)
        return f"{self.path}:{line}: {'.'.join(str(k) for k in keys)}"

    def fail(self, message, *keys):
        raise ImportError_(f"{self.where(*keys)}: {message}")

    def section(self, name, required=True):
        v = self.data.get(name)
        if v is None:
            if required:
                raise ImportError_(f"{self.path}: missing section '{name}'")
            return None
        if not isinstance(v, dict):
            self.fail("expected a map", name)
        return v

    def check_keys(self, section, allowed, *keys):
        for k in section:
            if k not in allowed:
                self.fail(f"unknown key '{k}' (known: {', '.join(allowed)})", *keys, k)


# ------------------------------------------------------------------------------------------------
# CSV with a column map

TIME_UNITS = {"s": 1e9, "ms": 1e6, "us": 1e3, "ns": 1.0}
ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}
RATE_UNITS = {"rad/s": 1.0, "deg/s": math.pi / 180.0}
ACCEL_UNITS = {"m/s^2": 1.0, "g": 9.80665}


def import_csv(args):
    m = MapFile(args.map)
    m.check_keys(m.data, ["time", "imu", "joints", "feet", "truth", "description"])
    try:
        f = open(args.log, encoding="utf-8")
    except OSError as e:
        raise ImportError_(f"{args.log}: cannot read: {e.strerror}")
    with f:
        header_line = f.readline()
        if not header_line.strip():
            raise ImportError_(f"{args.log}:1: no header line")
        header = [h.strip() for h in header_line.rstrip("\n").split(",")]
        index = {h: i for i, h in enumerate(header)}

        def col(name, *keys):
            if not isinstance(name, str):
                m.fail("expected a column name", *keys)
            if name not in index:
                m.fail(f"column '{name}' is not in {args.log}'s header ({len(header)} columns)",
                       *keys)
            return index[name]

        def cols(names, n, *keys):
            if not isinstance(names, list) or len(names) != n:
                m.fail(f"expected a list of {n} column names", *keys)
            return [col(c, *keys, i) for i, c in enumerate(names)]

        def unit(section, key, table, default, *keys):
            u = section.get(key, default)
            if u not in table:
                m.fail(f"unit '{u}' is not one of {', '.join(table)}", *keys, key)
            return table[u]

        t = m.section("time")
        m.check_keys(t, ["column", "unit"], "time")
        t_col = col(t.get("column"), "time", "column")
        t_scale = unit(t, "unit", TIME_UNITS, "s", "time")

        imu_m = m.section("imu")
        m.check_keys(imu_m, ["gyro", "accel", "gyro_unit", "accel_unit", "orientation"], "imu")
        gyro = cols(imu_m.get("gyro"), 3, "imu", "gyro")
        accel = cols(imu_m.get("accel"), 3, "imu", "accel")
        gyro_scale = unit(imu_m, "gyro_unit", RATE_UNITS, "rad/s", "imu")
        accel_scale = unit(imu_m, "accel_unit", ACCEL_UNITS, "m/s^2", "imu")

        jm = m.section("joints")
        m.check_keys(jm, ["names", "position", "velocity", "torque", "angle_unit"], "joints")
        names = jm.get("names")
        if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
            m.fail("expected a list of joint names", "joints", "names")
        angle_scale = unit(jm, "angle_unit", ANGLE_UNITS, "rad", "joints")
        pattern = {}
        for k in ("position", "velocity", "torque"):
            p = jm.get(k)
            if p is None:
                if k != "torque":
                    m.fail("missing: a column pattern such as '{name}_" + k[:3] + "'", "joints", k)
                continue
            if not isinstance(p, str) or "{name}" not in p:
                m.fail("expected a pattern with {name}, e.g. '{name}_pos'", "joints", k)
            pattern[k] = p
        joint_cols = []
        for n in names:
            joint_cols.append({k: col(p.replace("{name}", n), "joints", k)
                               for k, p in pattern.items()})
        joint_header = ["time_ns"]
        for n in names:
            joint_header += [f"{n}_q", f"{n}_qd"] + ([f"{n}_tau"] if "torque" in pattern else [])

        feet = m.section("feet", required=False) or {}
        foot_cols = []  # (leg, kind, [columns])
        contact_header = ["time_ns"]
        for leg, spec in feet.items():
            if not isinstance(spec, dict) or len(spec) != 1:
                m.fail("expected one of {wrench: [6 columns]}, {normal_force: column}, "
                       "{contact: column}", "feet", leg)
            kind, v = next(iter(spec.items()))
            if kind == "wrench":
                c = cols(v, 6, "feet", leg, "wrench")
                contact_header += [f"{leg}_{a}" for a in ("fx", "fy", "fz", "tx", "ty", "tz")]
            elif kind == "normal_force":
                c = [col(v, "feet", leg, "normal_force")]
                contact_header.append(f"{leg}_fz")
            elif kind == "contact":
                c = [col(v, "feet", leg, "contact")]
                contact_header.append(f"{leg}_contact")
            else:
                m.fail(f"unknown foot input '{kind}' (wrench, normal_force, contact)", "feet", leg)
            foot_cols.append((leg, kind, c))

        def orientation(o, *keys):
            """(kind, columns, scale) of an orientation entry of the map."""
            if not isinstance(o, dict):
                m.fail("expected {rpy: [r, p, y], unit: rad|deg} or {quaternion_wxyz: [...]} or "
                       "{quaternion_xyzw: [...]}", *keys)
            m.check_keys(o, ["rpy", "quaternion_wxyz", "quaternion_xyzw", "unit"], *keys)
            if "rpy" in o:
                return ("rpy", cols(o["rpy"], 3, *keys, "rpy"),
                        unit(o, "unit", ANGLE_UNITS, "rad", *keys))
            if "quaternion_wxyz" in o:
                return ("wxyz", cols(o["quaternion_wxyz"], 4, *keys, "quaternion_wxyz"), 1.0)
            if "quaternion_xyzw" in o:
                return ("xyzw", cols(o["quaternion_xyzw"], 4, *keys, "quaternion_xyzw"), 1.0)
            m.fail("needs rpy, quaternion_wxyz or quaternion_xyzw", *keys)

        # The IMU's own attitude filter (optional): orientation.csv, for the reference odometry.
        imu_rot = orientation(imu_m["orientation"], "imu", "orientation") \
            if "orientation" in imu_m else None
        truth_m = m.section("truth", required=False)
        truth_pos = truth_rot = None
        if truth_m is not None:
            m.check_keys(truth_m, ["position", "orientation"], "truth")
            truth_pos = cols(truth_m.get("position"), 3, "truth", "position")
            truth_rot = orientation(truth_m.get("orientation"), "truth", "orientation")

        prepare_out(args.out)
        refusals = Refusals(args.quiet)
        imu = Stream(os.path.join(args.out, "imu.csv"),
                     ["time_ns", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"])
        joints = Stream(os.path.join(args.out, "joints.csv"), joint_header)
        contacts = Stream(os.path.join(args.out, "contacts.csv"), contact_header) \
            if foot_cols else None
        truth = TumStream(os.path.join(args.out, "ground_truth.tum")) if truth_pos else None
        attitude = Stream(os.path.join(args.out, "orientation.csv"),
                          ["time_ns", "qw", "qx", "qy", "qz"]) if imu_rot else None
        last_t = None
        for line_no, line in enumerate(f, start=2):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            where = f"{args.log}:{line_no}"
            fields = line.rstrip("\n").split(",")
            if len(fields) != len(header):
                refusals.add("malformed", f"{where}: {len(fields)} fields, the header has "
                                          f"{len(header)}; row refused")
                continue
            try:
                tv = float(fields[t_col])
            except ValueError:
                refusals.add("malformed", f"{where}: time '{fields[t_col]}' is not a number")
                continue
            if not math.isfinite(tv):
                refusals.add("non_finite", f"{where}: time is NaN or infinite; row refused")
                continue
            t_ns = int(round(tv * t_scale))
            if last_t is not None and t_ns <= last_t:
                refusals.add("time_not_increasing",
                             f"{where}: time {t_ns} ns is not after the previous row's "
                             f"({last_t} ns); row refused")
                continue

            def num(c):
                return float(fields[c])

            try:
                g = [num(c) * gyro_scale for c in gyro]
                a = [num(c) * accel_scale for c in accel]
                jv = []
                for jc in joint_cols:
                    jv.append(num(jc["position"]) * angle_scale)
                    jv.append(num(jc["velocity"]) * angle_scale)
                    if "torque" in jc:
                        jv.append(num(jc["torque"]))
                fv = []
                for _, kind, c in foot_cols:
                    fv += [num(k) for k in c]
                tp = [num(c) for c in truth_pos] if truth_pos else None
                tr = [num(c) * truth_rot[2] for c in truth_rot[1]] if truth_rot else None
                ir = [num(c) * imu_rot[2] for c in imu_rot[1]] if imu_rot else None
            except ValueError as e:
                refusals.add("malformed", f"{where}: {e}; row refused")
                continue
            if not finite(g + a + jv + fv):
                refusals.add("non_finite", f"{where}: a NaN or infinite sensor value; "
                                           "row refused")
                continue
            last_t = t_ns
            imu.write(t_ns, g + a)
            joints.write(t_ns, jv)
            if contacts:
                contacts.write(t_ns, fv)
            if attitude:
                q = to_quat(imu_rot[0], ir)
                if q is None or not finite(list(q)):
                    refusals.add("orientation_bad", f"{where}: the IMU's attitude is NaN or its "
                                                    "quaternion not unit; attitude row refused")
                else:
                    attitude.write(t_ns, list(q))
            if truth and tp is not None:
                q = to_quat(truth_rot[0], tr)
                if q is None or not finite(tp + list(q)):
                    refusals.add("truth_bad", f"{where}: the truth pose is NaN or its "
                                              "quaternion not unit; truth row refused")
                else:
                    truth.write(t_ns, tp, q)
    for s in (imu, joints, contacts, truth, attitude):
        if s:
            s.close()
    description = m.data.get("description", f"imported from {os.path.basename(args.log)}")
    write_dataset_yaml(args.out, description, f"csv {args.log} with map {args.map}", imu, joints,
                       contacts, truth, legs=[leg for leg, _, _ in foot_cols] or None)
    print_summary(args.out, imu, joints, contacts, truth, refusals,
                  [f"joints: {len(names)} ({', '.join(names[:4])}{', ...' if len(names) > 4 else ''})"])
    if imu.rows == 0 or joints.rows == 0:
        print(f"{PROG}: no IMU or joint sample was imported", file=sys.stderr)
        return 3
    return 0


# ------------------------------------------------------------------------------------------------
# ROS 1 bags

IMU_TYPE = "sensor_msgs/Imu"
JOINT_TYPE = "sensor_msgs/JointState"
WRENCH_TYPE = "geometry_msgs/WrenchStamped"
TRUTH_TYPES = ("geometry_msgs/PoseStamped", "nav_msgs/Odometry", "geometry_msgs/TransformStamped",
               "tf2_msgs/TFMessage")
FLAG_TYPES = ("std_msgs/Bool",)


def open_bag(path):
    try:
        import rosbag
    except ImportError:
        raise ImportError_("python3-rosbag is missing (apt install python3-rosbag "
                           "python3-sensor-msgs python3-geometry-msgs python3-nav-msgs "
                           "python3-tf2-msgs); run with Debian's /usr/bin/python3")
    if not os.path.isfile(path):
        raise ImportError_(f"{path}: no such file")
    try:
        return rosbag.Bag(path, "r")
    except Exception as e:  # rosbag raises its own ROSBagException and others
        raise ImportError_(f"{path}: not a readable ROS 1 bag ({e})")


def config_joints(path):
    """[(leg, joint)] of a legato robot config, and the data names each joint answers to."""
    m = MapFile(path)
    robot = m.data.get("robot")
    if not isinstance(robot, dict) or not isinstance(robot.get("legs"), list):
        raise ImportError_(f"{path}: no robot.legs list (a legato robot config)")
    out = []
    for leg in robot["legs"]:
        for j in leg.get("joints", []):
            out.append((str(leg.get("name")), str(j.get("name"))))
    counts = {}
    for _, j in out:
        counts[j] = counts.get(j, 0) + 1
    names = {}
    for i, (leg, j) in enumerate(out):
        idx = [k for k, (l2, _) in enumerate(out) if l2 == leg].index(i)
        aliases = [f"{leg}_{j}"] + ([j] if counts[j] == 1 else []) + [f"{leg}_{idx}"]
        names[(leg, j)] = aliases
    return out, names


def stamp_ns(msg, t):
    h = getattr(msg, "header", None)
    if h is not None and (h.stamp.secs or h.stamp.nsecs):
        return h.stamp.secs * 1_000_000_000 + h.stamp.nsecs
    return t.secs * 1_000_000_000 + t.nsecs


def list_bag(args):
    bag = open_bag(args.bag)
    info = bag.get_type_and_topic_info()
    print(f"{args.bag}: {bag.get_message_count()} messages, "
          f"{bag.get_end_time() - bag.get_start_time():.3f} s")
    for topic, ti in sorted(info.topics.items()):
        print(f"  {topic}  {ti.msg_type}  {ti.message_count} messages"
              + (f"  {ti.frequency:.4g} Hz" if ti.frequency else ""))
    return 0


def parse_leg_topics(items, what):
    out = []
    for it in items or []:
        if "=" not in it:
            raise ImportError_(f"--{what} '{it}': expected LEG=TOPIC")
        leg, topic = it.split("=", 1)
        out.append((leg, topic))
    return out


def import_bag(args):
    if args.list:
        return list_bag(args)
    if not args.out or not args.imu_topic or not args.joints_topic:
        raise ImportError_("bag: --out, --imu-topic and --joints-topic are required "
                           "(--list shows the bag's topics)")
    bag = open_bag(args.bag)
    info = bag.get_type_and_topic_info().topics
    wrench = parse_leg_topics(args.wrench_topic, "wrench-topic")
    flags = parse_leg_topics(args.contact_topic, "contact-topic")
    if wrench and flags:
        raise ImportError_("--wrench-topic and --contact-topic exclude each other")

    def check(topic, types, option):
        if topic not in info:
            raise ImportError_(f"{args.bag}: no topic {topic} ({option}); the bag has: "
                               + ", ".join(sorted(info)))
        if info[topic].msg_type not in types:
            raise ImportError_(f"{args.bag}: topic {topic} ({option}) is "
                               f"{info[topic].msg_type}, not {' or '.join(types)}")
        return info[topic].msg_type

    chosen = {args.imu_topic: check(args.imu_topic, (IMU_TYPE,), "--imu-topic"),
              args.joints_topic: check(args.joints_topic, (JOINT_TYPE,), "--joints-topic")}
    for leg, t in wrench:
        chosen[t] = check(t, (WRENCH_TYPE,), f"--wrench-topic {leg}")
    for leg, t in flags:
        chosen[t] = check(t, FLAG_TYPES, f"--contact-topic {leg}")
    if args.truth_topic:
        chosen[args.truth_topic] = check(args.truth_topic, TRUTH_TYPES, "--truth-topic")
        if chosen[args.truth_topic] == "tf2_msgs/TFMessage" and not args.truth_frame:
            raise ImportError_(f"--truth-topic {args.truth_topic} is tf: give --truth-frame "
                               "(the base's child_frame_id)")
    for t, ty in chosen.items():
        print(f"{PROG}: {t}: {ty}, {info[t].message_count} messages")

    cfg_joints = None
    if args.config:
        cfg_joints, aliases = config_joints(args.config)

    prepare_out(args.out)
    refusals = Refusals(args.quiet)
    imu = Stream(os.path.join(args.out, "imu.csv"),
                 ["time_ns", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"])
    attitude = None  # orientation.csv, when the Imu messages carry their filter's attitude
    joints = None
    joint_order = None  # the data names written, in order
    has_effort = False
    legs = [leg for leg, _ in (wrench or flags)]
    contacts = None
    if wrench:
        contacts = Stream(os.path.join(args.out, "contacts.csv"),
                          ["time_ns"] + [f"{leg}_{a}" for leg in legs
                                         for a in ("fx", "fy", "fz", "tx", "ty", "tz")])
    elif flags:
        contacts = Stream(os.path.join(args.out, "contacts.csv"),
                          ["time_ns"] + [f"{leg}_contact" for leg in legs])
    leg_of_topic = {t: leg for leg, t in (wrench or flags)}
    latest = {}
    pending = [None]  # (time, values) of the contact row not yet written
    truth = TumStream(os.path.join(args.out, "ground_truth.tum")) if args.truth_topic else None
    last = {}

    def in_order(topic, t_ns):
        where = f"{topic} @ {t_ns} ns"
        if topic in last and t_ns <= last[topic]:
            refusals.add("time_not_increasing", f"{where}: stamp not after the previous "
                                                f"message's ({last[topic]} ns); refused")
            return False
        last[topic] = t_ns
        return True

    def flush_contact():
        if pending[0] is not None:
            contacts.write(*pending[0])
            pending[0] = None

    for topic, msg, t in bag.read_messages(topics=list(chosen)):
        ty = chosen[topic]
        if ty == "tf2_msgs/TFMessage":
            for tf in msg.transforms:
                if tf.child_frame_id.lstrip("/") != args.truth_frame.lstrip("/"):
                    continue
                if args.truth_parent and \
                        tf.header.frame_id.lstrip("/") != args.truth_parent.lstrip("/"):
                    continue
                t_ns = stamp_ns(tf, t)
                p, q = tf.transform.translation, tf.transform.rotation
                write_truth(truth, refusals, topic, t_ns, (p.x, p.y, p.z), (q.w, q.x, q.y, q.z),
                            in_order)
            continue
        t_ns = stamp_ns(msg, t)
        where = f"{topic} @ {t_ns} ns"
        if ty == IMU_TYPE:
            w, a = msg.angular_velocity, msg.linear_acceleration
            v = [w.x, w.y, w.z, a.x, a.y, a.z]
            if not finite(v):
                refusals.add("non_finite", f"{where}: a NaN or infinite IMU value; refused")
            elif in_order(topic, t_ns):
                imu.write(t_ns, v)
                # sensor_msgs/Imu: orientation_covariance[0] == -1 means "no orientation".
                o = msg.orientation
                if msg.orientation_covariance[0] != -1.0 and (o.w or o.x or o.y or o.z):
                    q = unit_quat((o.w, o.x, o.y, o.z))
                    if q is not None and finite(list(q)):
                        if attitude is None:
                            attitude = Stream(os.path.join(args.out, "orientation.csv"),
                                              ["time_ns", "qw", "qx", "qy", "qz"])
                        attitude.write(t_ns, list(q))
        elif ty == JOINT_TYPE:
            names = list(msg.name)
            if joint_order is None:
                has_effort = len(msg.effort) == len(names) and len(names) > 0
                if cfg_joints is not None:
                    joint_order = []
                    missing = []
                    for lj in cfg_joints:
                        hit = [n for n in aliases[lj] if n in names]
                        if hit:
                            joint_order.append(hit[0])
                        else:
                            missing.append(f"{lj[0]}/{lj[1]} (as {' or '.join(aliases[lj])})")
                    if missing:
                        raise ImportError_(f"{where}: the config's joints " + ", ".join(missing)
                                           + " are not in the message's names: "
                                           + ", ".join(names))
                    unknown = [n for n in names if n not in joint_order]
                    if unknown:
                        refusals.add("unknown_joint", f"{where}: joints {', '.join(unknown)} "
                                                      "are not the config's; ignored")
                else:
                    joint_order = names
                header = ["time_ns"]
                for n in joint_order:
                    header += [f"{n}_q", f"{n}_qd"] + ([f"{n}_tau"] if has_effort else [])
                joints = Stream(os.path.join(args.out, "joints.csv"), header)
                print(f"{PROG}: joints: {', '.join(joint_order)}"
                      + ("" if has_effort else " (no effort in the messages: no _tau columns)"))
            idx = {n: i for i, n in enumerate(names)}
            if any(n not in idx for n in joint_order):
                refusals.add("missing_joint", f"{where}: lacks joints "
                             + ", ".join(n for n in joint_order if n not in idx) + "; refused")
                continue
            if len(msg.position) != len(names) or len(msg.velocity) != len(names) or \
                    (has_effort and len(msg.effort) != len(names)):
                refusals.add("malformed", f"{where}: position/velocity/effort lengths differ "
                                          "from the names'; refused")
                continue
            v = []
            for n in joint_order:
                i = idx[n]
                v += [msg.position[i], msg.velocity[i]] + ([msg.effort[i]] if has_effort else [])
            if not finite(v):
                refusals.add("non_finite", f"{where}: a NaN or infinite joint value; refused")
            elif in_order(topic, t_ns):
                joints.write(t_ns, v)
        elif ty in (WRENCH_TYPE,) + FLAG_TYPES:
            leg = leg_of_topic[topic]
            if ty == WRENCH_TYPE:
                f_, tq = msg.wrench.force, msg.wrench.torque
                v = [f_.x, f_.y, f_.z, tq.x, tq.y, tq.z]
            else:
                v = [1.0 if msg.data else 0.0]
            if not finite(v):
                refusals.add("non_finite", f"{where}: a NaN or infinite value; refused")
                continue
            if not in_order(topic, t_ns):
                continue
            latest[leg] = v
            if len(latest) < len(legs):
                continue  # every foot once before the first row
            row = [x for lg in legs for x in latest[lg]]
            if pending[0] is not None and pending[0][0] == t_ns:
                pending[0] = (t_ns, row)
            else:
                if pending[0] is not None and t_ns < pending[0][0]:
                    refusals.add("time_not_increasing", f"{where}: before the last contact row;"
                                                        " refused")
                    continue
                flush_contact()
                pending[0] = (t_ns, row)
        else:  # truth
            if ty == "nav_msgs/Odometry":
                pose = msg.pose.pose
                p, q = pose.position, pose.orientation
            elif ty == "geometry_msgs/PoseStamped":
                p, q = msg.pose.position, msg.pose.orientation
            else:
                p, q = msg.transform.translation, msg.transform.rotation
            write_truth(truth, refusals, topic, t_ns, (p.x, p.y, p.z), (q.w, q.x, q.y, q.z),
                        in_order)
    if contacts:
        flush_contact()
    bag.close()
    if joints is None:
        joints = Stream(os.path.join(args.out, "joints.csv"), ["time_ns"])
    for s in (imu, joints, contacts, truth, attitude):
        if s:
            s.close()
    write_dataset_yaml(args.out, f"imported from {os.path.basename(args.bag)}",
                       f"ROS 1 bag {args.bag}", imu, joints, contacts, truth, legs or None)
    print_summary(args.out, imu, joints, contacts, truth, refusals)
    if imu.rows == 0 or joints.rows == 0:
        print(f"{PROG}: no IMU or joint sample was imported", file=sys.stderr)
        return 3
    return 0


def write_truth(truth, refusals, topic, t_ns, p, q, in_order):
    qn = unit_quat(q)
    if qn is None or not finite(list(p) + list(q)):
        refusals.add("truth_bad", f"{topic} @ {t_ns} ns: a NaN pose or a quaternion that is not "
                                  "unit; refused")
    elif in_order(topic, t_ns):
        truth.write(t_ns, p, qn)


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description="A robot's log into a legato dataset "
                                 "(docs/dataset.md).")
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("csv", help="a CSV log with a YAML column map")
    c.add_argument("log")
    c.add_argument("--map", required=True, help="the column map (docs/offline.md)")
    c.add_argument("--out", required=True)
    c.add_argument("--quiet", action="store_true")
    b = sub.add_parser("bag", help="a ROS 1 bag")
    b.add_argument("bag")
    b.add_argument("--out")
    b.add_argument("--list", action="store_true", help="list the bag's topics and types")
    b.add_argument("--imu-topic")
    b.add_argument("--joints-topic")
    b.add_argument("--config", help="a legato robot config: joints matched by name to its own")
    b.add_argument("--wrench-topic", action="append", metavar="LEG=TOPIC",
                   help="a foot's geometry_msgs/WrenchStamped (repeat per foot)")
    b.add_argument("--contact-topic", action="append", metavar="LEG=TOPIC",
                   help="a foot's std_msgs/Bool contact flag (repeat per foot)")
    b.add_argument("--truth-topic", help="PoseStamped, Odometry, TransformStamped or tf")
    b.add_argument("--truth-frame", help="tf: the base's child_frame_id")
    b.add_argument("--truth-parent", help="tf: the world's frame_id (default: any)")
    b.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv[1:])
    try:
        return import_csv(args) if args.cmd == "csv" else import_bag(args)
    except ImportError_ as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
