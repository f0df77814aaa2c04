"""A Foxglove WebSocket client written from the protocol spec (ws-protocol's
foxglove.websocket.v1), with `websockets` for the socket and `protobuf` to decode messages
with the schemas the server advertises. Expects the channels /cloud, /tracks and
/detections, subscribes to the given ones (default all), decodes the first message of each
and prints what it saw as one JSON line.

The SDK's server negotiates the subprotocol under its newer name, `foxglove.sdk.v1` (the
same messages as `foxglove.websocket.v1`), and refuses a client that offers only the old
name; the client checks both.

usage: foxglove_client.py ws://127.0.0.1:PORT [TOPIC ...]
"""

import base64
import json
import struct
import sys

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

SUBPROTOCOL = "foxglove.sdk.v1"
OLD_SUBPROTOCOL = "foxglove.websocket.v1"
TOPICS = ["/cloud", "/tracks", "/detections"]
MESSAGE_DATA = 0x01  # server binary opcode


def message_class(channel):
    """The protobuf class for a channel, built from its advertised FileDescriptorSet."""
    assert channel["encoding"] == "protobuf", channel
    assert channel["schemaEncoding"] == "protobuf", channel
    files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel["schema"])).file
    pool = descriptor_pool.DescriptorPool()
    added = set()
    # A file can only be added after the files it imports.
    while len(added) < len(files):
        ready = [f for f in files if f.name not in added and all(d in added for d in f.dependency)]
        assert ready, "schema imports a file it does not contain"
        for f in ready:
            pool.Add(f)
            added.add(f.name)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(channel["schemaName"]))


def decode_cloud(m):
    fields = [(f.name, f.offset, f.type) for f in m.fields]
    stride = m.point_stride
    assert len(m.data) % stride == 0, (len(m.data), stride)
    points = []
    for i in range(0, len(m.data), stride):
        # Every field is FLOAT32 (type 7): read each at its own offset, little-endian.
        assert all(t == 7 for _, _, t in fields), fields
        points.append([struct.unpack_from("<f", m.data, i + off)[0] for _, off, _ in fields])
    return {
        "frame_id": m.frame_id,
        "timestamp": [m.timestamp.seconds, m.timestamp.nanos],
        "stride": stride,
        "fields": [name for name, _, _ in fields],
        "offsets": [off for _, off, _ in fields],
        "points": points,
    }


def decode_scene(m):
    return {
        "deletions": [[d.type, d.id] for d in m.deletions],
        "entities": [
            {
                "id": e.id,
                "frame_id": e.frame_id,
                "cubes": [[c.pose.position.x, c.pose.position.y, c.pose.position.z] for c in e.cubes],
                "spheres": len(e.spheres),
                "texts": [t.text for t in e.texts],
            }
            for e in m.entities
        ],
    }


def old_name_is_refused(url):
    try:
        with connect(url, subprotocols=[OLD_SUBPROTOCOL], open_timeout=10):
            return False
    except InvalidStatus as e:
        return e.response.status_code == 400


def main(url, topics):
    refused = old_name_is_refused(url)
    with connect(url, subprotocols=[SUBPROTOCOL], open_timeout=10) as ws:
        assert ws.subprotocol == SUBPROTOCOL, ws.subprotocol
        server_info, channels = None, {}
        while server_info is None or not all(t in channels for t in TOPICS):
            msg = json.loads(ws.recv(timeout=10))
            if msg["op"] == "serverInfo":
                server_info = msg
            elif msg["op"] == "advertise":
                channels.update({c["topic"]: c for c in msg["channels"]})
        subs = {i + 1: channels[t] for i, t in enumerate(topics)}
        ws.send(json.dumps({
            "op": "subscribe",
            "subscriptions": [{"id": i, "channelId": c["id"]} for i, c in subs.items()],
        }))
        classes = {i: message_class(c) for i, c in subs.items()}
        seen = {}
        while len(seen) < len(subs):
            frame = ws.recv(timeout=10)
            if isinstance(frame, str) or frame[0] != MESSAGE_DATA:
                continue  # status, time and other ops
            sub_id, log_time = struct.unpack_from("<IQ", frame, 1)
            topic = subs[sub_id]["topic"]
            if topic in seen:
                continue
            m = classes[sub_id].FromString(frame[13:])
            seen[topic] = decode_cloud(m) if topic == "/cloud" else decode_scene(m)
            seen[topic]["log_time"] = log_time
        print(json.dumps({
            "server_name": server_info.get("name"),
            "subprotocol": ws.subprotocol,
            "old_subprotocol_refused": refused,
            "schemas": {t: c["schemaName"] for t, c in channels.items()},
            **seen,
        }))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:] or TOPICS)
