#!/usr/bin/env python3
"""ROS 2 type hashes (RIHS01) of adit's message types, for the USER_DATA "typehash=...;"
that Iron/Jazzy's rmw_cyclonedds reads from every endpoint (without it, ROS 2 graph tools
warn once per endpoint: the shared notes, notes/ros2-px4-wire.md 1.6).

The algorithm is rosidl_generator_type_description's calculate_type_hash: SHA-256 over the
JSON of the type description ({"type_description": {type_name, fields}, "referenced_type_
descriptions": [sorted by name]}), default values removed, json.dumps separators
(', ', ': '); field type ids from type_description_interfaces/FieldType (nested 1, int8 2,
uint8 3, ..., string 17, bounded string 21; +48 fixed array, +96 bounded sequence, +144
sequence). Before printing anything it recomputes the hashes the notes list for the
standard types (Time, Header, Pose, PoseStamped, Odometry, Path, OccupancyGrid, LaserScan)
and fails if one differs, so a wrong reading of the algorithm cannot go unnoticed.

Usage: ros_type_hash.py [--msg-dir tools/ros2/msg] [--check-sources DIR]
  prints "pkg/msg/Type RIHS01_..." lines; --check-sources: instead, checks that the hash of
  every adit and PX4 type appears in DIR's .cpp files (platform/dds: the QoS tables).
Exit status: 0, or 1 when the self-check (or --check-sources) fails, 2 on a .msg it cannot
parse.
"""

import argparse
import hashlib
import json
import os
import re
import sys

PRIMITIVE = {"int8": 2, "uint8": 3, "int16": 4, "uint16": 5, "int32": 6, "uint32": 7, "int64": 8,
             "uint64": 9, "float32": 10, "float64": 11, "char": 13, "bool": 15, "byte": 16,
             "string": 17}
BOUNDED_STRING = 21

# The standard definitions adit uses (ros2/common_interfaces, rcl_interfaces; identical on
# Humble, Iron and Jazzy), in .msg syntax, fully qualified nested names.
STANDARD = {
    "builtin_interfaces/msg/Time": "int32 sec\nuint32 nanosec",
    "std_msgs/msg/Header": "builtin_interfaces/msg/Time stamp\nstring frame_id",
    "geometry_msgs/msg/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/msg/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/msg/Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    "geometry_msgs/msg/Pose": "geometry_msgs/msg/Point position\ngeometry_msgs/msg/Quaternion orientation",
    "geometry_msgs/msg/Twist": "geometry_msgs/msg/Vector3 linear\ngeometry_msgs/msg/Vector3 angular",
    "geometry_msgs/msg/PoseWithCovariance": "geometry_msgs/msg/Pose pose\nfloat64[36] covariance",
    "geometry_msgs/msg/TwistWithCovariance": "geometry_msgs/msg/Twist twist\nfloat64[36] covariance",
    "geometry_msgs/msg/PoseStamped": "std_msgs/msg/Header header\ngeometry_msgs/msg/Pose pose",
    "nav_msgs/msg/Odometry": "std_msgs/msg/Header header\nstring child_frame_id\n"
                             "geometry_msgs/msg/PoseWithCovariance pose\ngeometry_msgs/msg/TwistWithCovariance twist",
    "nav_msgs/msg/Path": "std_msgs/msg/Header header\ngeometry_msgs/msg/PoseStamped[] poses",
    "nav_msgs/msg/MapMetaData": "builtin_interfaces/msg/Time map_load_time\nfloat32 resolution\nuint32 width\n"
                                "uint32 height\ngeometry_msgs/msg/Pose origin",
    "nav_msgs/msg/OccupancyGrid": "std_msgs/msg/Header header\nnav_msgs/msg/MapMetaData info\nint8[] data",
    "sensor_msgs/msg/LaserScan": "std_msgs/msg/Header header\nfloat32 angle_min\nfloat32 angle_max\n"
                                 "float32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\n"
                                 "float32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities",
    # px4_msgs (release/1.15 .. main), constants left out (they are not part of the hash).
    "px4_msgs/msg/TrajectorySetpoint": "uint64 timestamp\nfloat32[3] position\nfloat32[3] velocity\n"
                                       "float32[3] acceleration\nfloat32[3] jerk\nfloat32 yaw\nfloat32 yawspeed",
    "px4_msgs/msg/OffboardControlMode": "uint64 timestamp\nbool position\nbool velocity\nbool acceleration\n"
                                        "bool attitude\nbool body_rate\nbool thrust_and_torque\nbool direct_actuator",
    "px4_msgs/msg/VehicleOdometry": "uint64 timestamp\nuint64 timestamp_sample\nuint8 pose_frame\n"
                                    "float32[3] position\nfloat32[4] q\nuint8 velocity_frame\nfloat32[3] velocity\n"
                                    "float32[3] angular_velocity\nfloat32[3] position_variance\n"
                                    "float32[3] orientation_variance\nfloat32[3] velocity_variance\n"
                                    "uint8 reset_counter\nint8 quality",
}

KNOWN = {  # the notes' hashes (recomputed there, matching Jazzy's)
    "builtin_interfaces/msg/Time": "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
    "std_msgs/msg/Header": "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01",
    "geometry_msgs/msg/Pose": "RIHS01_d501954e9476cea2996984e812054b68026ae0bfae789d9a10b23daf35cc90fa",
    "geometry_msgs/msg/PoseStamped": "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8",
    "nav_msgs/msg/Odometry": "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0",
    "nav_msgs/msg/Path": "RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b",
    "nav_msgs/msg/OccupancyGrid": "RIHS01_8d348150c12913a31ee0ec170fbf25089e4745d17035792a1ba94d6f0bc0cfc7",
    "sensor_msgs/msg/LaserScan": "RIHS01_64c191398013af96509d518dac71d5164f9382553fce5c1f8cca5be7924bd828",
}

FIELD = re.compile(r"^([A-Za-z0-9_/]+?)(<=\d+)?(\[(<=)?(\d*)\])?\s+([a-z][a-z0-9_]*)\s*$")


def parse(name, text, package):
    fields = []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line or "=" in line.replace("<=", ""):  # comments, constants
            continue
        m = FIELD.match(line)
        if not m:
            raise ValueError(f"{name}: line {n}: cannot parse '{raw.strip()}'")
        base, strbound, array, bounded, size, fname = m.groups()
        string_capacity = 0
        nested = ""
        if base in PRIMITIVE:
            tid = PRIMITIVE[base]
            if base == "string" and strbound:
                tid, string_capacity = BOUNDED_STRING, int(strbound[2:])
        else:
            tid = 1
            nested = base if "/" in base else f"{package}/msg/{base}"
            if nested.count("/") == 1:  # pkg/Type
                p, t = nested.split("/")
                nested = f"{p}/msg/{t}"
        capacity = 0
        if array is not None:
            if bounded:
                tid, capacity = tid + 96, int(size)
            elif size:
                tid, capacity = tid + 48, int(size)
            else:
                tid += 144
        fields.append({"name": fname, "type": {"type_id": tid, "capacity": capacity,
                                               "string_capacity": string_capacity, "nested_type_name": nested}})
    return fields


def rihs(name, types):
    def refs(n, acc):
        for f in types[n]:
            nested = f["type"]["nested_type_name"]
            if nested and nested not in acc:
                if nested not in types:
                    raise ValueError(f"{n}: unknown nested type {nested}")
                acc.add(nested)
                refs(nested, acc)
        return acc
    desc = {"type_description": {"type_name": name, "fields": types[name]},
            "referenced_type_descriptions": [{"type_name": r, "fields": types[r]} for r in sorted(refs(name, set()))]}
    text = json.dumps(desc, separators=(", ", ": "), ensure_ascii=True, allow_nan=False)
    return "RIHS01_" + hashlib.sha256(text.encode("utf-8")).hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--msg-dir", default=os.path.join(os.path.dirname(__file__), "..", "ros2", "msg"))
    ap.add_argument("--check-sources", metavar="DIR")
    args = ap.parse_args()
    types = {}
    try:
        for name, text in STANDARD.items():
            types[name] = parse(name, text, name.split("/")[0])
        for leaf in sorted(os.listdir(args.msg_dir)):
            if leaf.endswith(".msg"):
                with open(os.path.join(args.msg_dir, leaf)) as f:
                    types[f"adit/msg/{leaf[:-4]}"] = parse(leaf, f.read(), "adit")
        hashes = {n: rihs(n, types) for n in types}
    except (OSError, ValueError) as e:
        print(f"ros_type_hash.py: {e}", file=sys.stderr)
        return 2
    bad = [n for n, h in KNOWN.items() if hashes[n] != h]
    for n in bad:
        print(f"ros_type_hash.py: self-check failed for {n}: {hashes[n]} != {KNOWN[n]}", file=sys.stderr)
    if bad:
        return 1
    if args.check_sources:
        text = ""
        for leaf in sorted(os.listdir(args.check_sources)):
            if leaf.endswith(".cpp"):
                with open(os.path.join(args.check_sources, leaf)) as f:
                    text += f.read()
        wanted = [n for n in hashes if n.startswith(("adit/", "px4_msgs/")) and n != "adit/msg/StageFigure"]
        missing = [n for n in wanted if hashes[n] not in text]
        for n in missing:
            print(f"ros_type_hash.py: {args.check_sources}: no USER_DATA hash for {n} ({hashes[n]})", file=sys.stderr)
        print(f"ros_type_hash.py: {len(wanted) - len(missing)} of {len(wanted)} adit and PX4 type hashes found in {args.check_sources}")
        return 1 if missing else 0
    for n in sorted(hashes):
        print(n, hashes[n])
    return 0


if __name__ == "__main__":
    sys.exit(main())
