"""Check ros2-msgs against rosbags (PyPI), an independent ROS 2 CDR / bag implementation.

Usage: rosbags_check.py DIR. DIR holds, from tests/rosbags.rs: <name>.cdr (one CDR
message), <name>.json (the message it encodes, as our JSON), <name>.msg (our ros2msg
definition text) and bag.mcap (a ROS 2 bag written with ros2_msgs::bag). Prints one line
per check; exits non-zero with the reason on the first mismatch.
"""

import json
import struct
import sys
from pathlib import Path

from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

TYPES = {
    "cloud": "sensor_msgs/msg/PointCloud2",
    "tracks": "visualization_msgs/msg/MarkerArray",
    "detections": "vision_msgs/msg/Detection3DArray",
}


def fail(msg):
    print(f"MISMATCH: {msg}")
    sys.exit(1)


def same(what, got, want):
    if got != want:
        fail(f"{what}: rosbags reads {got!r}, expected {want!r}")


def f32(x):
    """x as the nearest float32, as a Python float (what f32 → f64 gives exactly)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def check_header(what, h, ours):
    same(f"{what}.stamp", h.stamp.sec * 10**9 + h.stamp.nanosec, ours["stamp_ns"])
    same(f"{what}.frame_id", h.frame_id, ours["frame_id"])


def check_cloud(m, ours):
    check_header("header", m.header, ours["header"])
    same("height", m.height, 1)
    same("width", m.width, len(ours["points"]))
    same("fields", [(f.name, f.offset, f.datatype, f.count) for f in m.fields],
         [("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 8, 7, 1), ("doppler", 12, 7, 1), ("power", 16, 7, 1)])
    same("point_step", m.point_step, 20)
    same("row_step", m.row_step, 20 * len(ours["points"]))
    data = bytes(m.data)
    for i, p in enumerate(ours["points"]):
        got = struct.unpack_from("<5f", data, 20 * i)
        same(f"point {i}", got, tuple(f32(p[k]) for k in ("x", "y", "z", "v", "power")))


def check_tracks(m, ours):
    tracks = ours["tracks"]
    same("marker count", len(m.markers), 1 + 2 * len(tracks))
    same("markers[0].action (DELETEALL)", m.markers[0].action, 3)
    for i, t in enumerate(tracks):
        body, label = m.markers[1 + 2 * i], m.markers[2 + 2 * i]
        check_header(f"track {i} header", body.header, ours["header"])
        same(f"track {i} body", (body.ns, body.id, body.type, body.action), ("tracks", t["id"], 2, 0))
        same(f"track {i} label", (label.ns, label.id, label.type), ("track_labels", t["id"], 9))
        pos = tuple(f32(v) for v in t["position"])
        same(f"track {i} position", (body.pose.position.x, body.pose.position.y, body.pose.position.z), pos)
        same(f"track {i} orientation", body.pose.orientation.w, 1.0)
        same(f"track {i} label text", label.text, f"{t['id']} {t['class']} {t['state'].lower()}")
        same(f"track {i} label height", label.pose.position.z, pos[2] + 0.6)


def check_detections(m, ours):
    check_header("header", m.header, ours["header"])
    dets = ours["detections"]
    same("detection count", len(m.detections), len(dets))
    for i, (got, d) in enumerate(zip(m.detections, dets)):
        check_header(f"detection {i} header", got.header, ours["header"])
        same(f"detection {i} results", len(got.results), 1)
        h = got.results[0].hypothesis
        same(f"detection {i} hypothesis", (h.class_id, h.score), (d["class"], f32(d["score"])))
        c, s = got.bbox.center.position, got.bbox.size
        same(f"detection {i} bbox.center", (c.x, c.y, c.z), tuple(f32(v) for v in d["position"]))
        same(f"detection {i} bbox.size", (s.x, s.y, s.z), tuple(f32(v) for v in d["extent"]))
        same(f"detection {i} covariance", list(got.results[0].pose.covariance), [0.0] * 36)
        same(f"detection {i} id", got.id, str(d["cluster_id"]))


CHECKS = {"cloud": check_cloud, "tracks": check_tracks, "detections": check_detections}


def main():
    folder = Path(sys.argv[1])
    store = get_typestore(Stores.ROS2_HUMBLE)
    for name, ty in TYPES.items():
        # Our definition text, parsed by rosbags: every type it defines must equal the
        # one rosbags ships for Humble (vision_msgs is not shipped: it is registered).
        defined = get_types_from_msg((folder / f"{name}.msg").read_text(), ty)
        for t, fields in defined.items():
            if t in store.fielddefs:
                same(f"definition of {t}", fields, store.fielddefs[t])
        store.register({t: f for t, f in defined.items() if t not in store.fielddefs})
        print(f"ok: {ty}: our ros2msg definition parses; {len(defined)} types, those rosbags ships for Humble equal")

        data = (folder / f"{name}.cdr").read_bytes()
        ours = json.loads((folder / f"{name}.json").read_text())
        msg = store.deserialize_cdr(data, ty)
        CHECKS[name](msg, ours)
        again = store.serialize_cdr(msg, ty)
        if bytes(again) != data:
            fail(f"{ty}: rosbags serialises the message it read to {len(again)} bytes that differ from ours ({len(data)} bytes)")
        print(f"ok: {ty}: rosbags deserialises our {len(data)} bytes to the expected values and serialises them back byte for byte")

    bag = folder / "bag.mcap"
    with Reader(bag) as reader:
        topics = {c.topic: (c.msgtype, c.msgcount) for c in reader.connections}
        same("bag topics", topics, {
            "/source/cloud": (TYPES["cloud"], 2),
            "/tracker/tracks": (TYPES["tracks"], 2),
            "/classify/detections": (TYPES["detections"], 2),
        })
        for c in reader.connections:
            same(f"{c.topic} QoS profiles", len(c.ext.offered_qos_profiles), 1)
            same(f"{c.topic} serialization", c.ext.serialization_format, "cdr")
        raw = {(c.topic, t): d for c, t, d in reader.messages()}
    for name, topic in [("cloud", "/source/cloud"), ("tracks", "/tracker/tracks"), ("detections", "/classify/detections")]:
        ours = json.loads((folder / f"{name}.json").read_text())
        data = raw.get((topic, ours["header"]["stamp_ns"]))
        if data != (folder / f"{name}.cdr").read_bytes():
            fail(f"bag {topic} at log time {ours['header']['stamp_ns']}: not our CDR message")
    print(f"ok: rosbags.rosbag2.Reader opens bag.mcap: 3 topics with types, counts, QoS; {len(raw)} messages, each our CDR bytes at its stamp")

    # AnyReader builds its types from the bag's own ros2msg schemas.
    with AnyReader([bag]) as reader:
        n = 0
        for c, _, data in reader.messages():
            reader.deserialize(data, c.msgtype)
            n += 1
    same("AnyReader messages", n, 6)
    print("ok: rosbags.highlevel.AnyReader deserialises all 6 messages with the bag's own definitions")


main()
