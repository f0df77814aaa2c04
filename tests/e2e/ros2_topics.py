"""The ROS 2 side of tests/e2e/ros2_topics.rs, written against rmw_zenoh's docs/design.md
with Python eclipse-zenoh only (no ROS): what a ROS 2 machine with rmw_zenoh would see of
the runtime's topics, and what it would send.

  listen ENDPOINT KEY TOKEN... : connect, check that exactly these liveliness tokens exist
      (under @ros2_lv/**), subscribe to KEY, decode each CDR PointCloud2 sample and its
      attachment, print one JSON line per sample, stop 2 s after the last one.
  publish ENDPOINT KEY MS_TOKEN COUNT : connect, wait for the subscription token, then put
      COUNT PointCloud2 samples (x, y, z, intensity float32 and a uint16 ring, 18-byte
      points) on KEY with rmw_zenoh attachments (seq 1..COUNT); print what was sent.

Exit status 0 when the checks pass; the reason on stderr otherwise.
"""

import json
import struct
import sys
import time

import zenoh

try:
    import xxhash
except ImportError:  # the GID check needs it; the caller says whether that is fatal
    xxhash = None


def session(endpoint):
    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(conf)


def tokens(s):
    return sorted(str(r.ok.key_expr) for r in s.liveliness().get("@ros2_lv/**", timeout=2.0) if r.ok)


class Cdr:
    """Little-endian plain CDR; alignment counts from the byte after the 4-byte header."""

    def __init__(self, data):
        if data[:4] != b"\x00\x01\x00\x00":
            raise ValueError(f"encapsulation header {data[:4].hex()} is not CDR_LE")
        self.data, self.pos = data, 4

    def take(self, fmt, size):
        self.pos += (-(self.pos - 4)) % size
        (v,) = struct.unpack_from("<" + fmt, self.data, self.pos)
        self.pos += size
        return v

    def string(self):
        n = self.take("I", 4)
        s = self.data[self.pos : self.pos + n]
        self.pos += n
        assert s.endswith(b"\x00"), "strings end with NUL"
        return s[:-1].decode()

    def blob(self):
        n = self.take("I", 4)
        b = self.data[self.pos : self.pos + n]
        self.pos += n
        return b


FORMATS = {1: "b", 2: "B", 3: "h", 4: "H", 5: "i", 6: "I", 7: "f", 8: "d"}


def decode_cloud(data):
    r = Cdr(data)
    sec, nanosec, frame_id = r.take("i", 4), r.take("I", 4), r.string()
    height, width = r.take("I", 4), r.take("I", 4)
    fields = []
    for _ in range(r.take("I", 4)):
        fields.append((r.string(), r.take("I", 4), r.take("B", 1), r.take("I", 4)))
    big, step, row_step = r.take("B", 1), r.take("I", 4), r.take("I", 4)
    blob, dense = r.blob(), r.take("B", 1)
    assert r.pos == len(data), f"{len(data) - r.pos} bytes after is_dense"
    assert not big and height == 1 and row_step == step * width and len(blob) == row_step
    points = []
    for i in range(width):
        p = {}
        for name, off, dt, count in fields:
            fmt = FORMATS[dt]
            p[name] = struct.unpack_from("<" + fmt, blob, i * step + off)[0]
        points.append(p)
    return {
        "stamp_ns": sec * 1_000_000_000 + nanosec,
        "frame_id": frame_id,
        "fields": [[n, o, d, c] for n, o, d, c in fields],
        "point_step": step,
        "is_dense": bool(dense),
        "points": points,
    }


def attachment(raw):
    assert len(raw) == 33, f"attachment of {len(raw)} bytes, rmw_zenoh writes 33"
    seq, stamp = struct.unpack_from("<qq", raw, 0)
    assert raw[16] == 16, f"GID length byte {raw[16]}"
    return seq, stamp, raw[17:]


def listen(endpoint, key, expected):
    s = session(endpoint)
    seen, deadline = [], time.time() + 5.0
    while time.time() < deadline:  # the graph's tokens may take a moment to reach us
        now = tokens(s)
        seen = now or seen  # keep the last non-empty answer for the message
        if now == sorted(expected):
            break
        time.sleep(0.1)
    if seen != sorted(expected):
        sys.exit(f"liveliness tokens: expected {sorted(expected)}, got {seen}")
    mp = [t for t in expected if "/MP/" in t][0]
    gid = xxhash.xxh3_128_intdigest(mp.encode()).to_bytes(16, "little") if xxhash else None
    samples = []
    sub = s.declare_subscriber(key, lambda sample: samples.append(sample))
    last = time.time()
    count = 0
    while time.time() - last < 2.0:
        time.sleep(0.05)
        while count < len(samples):
            sample = samples[count]
            count += 1
            last = time.time()
            assert str(sample.key_expr) == key, sample.key_expr
            seq, stamp, sample_gid = attachment(sample.attachment.to_bytes())
            if gid is not None:
                assert sample_gid == gid, f"GID {sample_gid.hex()}, xxh3-128 of the MP token is {gid.hex()}"
            out = decode_cloud(sample.payload.to_bytes())
            out.update(seq=seq, source_timestamp=stamp, gid_checked=gid is not None)
            print(json.dumps(out), flush=True)
    sub.undeclare()
    s.close()


def cloud_cdr(i):
    """A PointCloud2 as a LiDAR driver might send it: another layout than the runtime's."""
    fields = [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 12, 7), ("ring", 16, 4)]
    step = 18
    pts = [(0.5 * i + k, -1.0 - k, 0.25 * k, 10.0 * k + i, k) for k in range(4)]
    blob = b"".join(struct.pack("<ffffH", *p) for p in pts)
    out = bytearray(b"\x00\x01\x00\x00")

    def put(fmt, size, v):
        out.extend(b"\x00" * ((-(len(out) - 4)) % size))
        out.extend(struct.pack("<" + fmt, v))

    def string(v):
        put("I", 4, len(v) + 1)
        out.extend(v.encode() + b"\x00")

    put("i", 4, 1_700_000_000 + i)
    put("I", 4, 5_000 * i)
    string("velodyne")
    put("I", 4, 1)
    put("I", 4, len(pts))
    put("I", 4, len(fields))
    for name, off, dt in fields:
        string(name)
        put("I", 4, off)
        put("B", 1, dt)
        put("I", 4, 1)
    put("B", 1, 0)
    put("I", 4, step)
    put("I", 4, step * len(pts))
    put("I", 4, len(blob))
    out.extend(blob)
    put("B", 1, 1)
    return bytes(out), pts


def publish(endpoint, key, ms_token, count):
    s = session(endpoint)
    for _ in range(100):
        if ms_token in tokens(s):
            break
        time.sleep(0.1)
    else:
        sys.exit(f"no subscription token {ms_token}; got {tokens(s)}")
    pub = s.declare_publisher(key)
    time.sleep(0.3)  # let the subscriber's declaration settle before the first put
    gid = bytes(range(16))
    for i in range(1, count + 1):
        data, pts = cloud_cdr(i)
        att = struct.pack("<qq", i, time.time_ns()) + bytes([16]) + gid
        pub.put(data, attachment=att)
        print(json.dumps({"seq": i, "stamp_ns": (1_700_000_000 + i) * 1_000_000_000 + 5_000 * i, "points": pts}), flush=True)
        time.sleep(0.05)
    time.sleep(0.5)
    s.close()


if __name__ == "__main__":
    mode, endpoint, key = sys.argv[1:4]
    if mode == "listen":
        listen(endpoint, key, sys.argv[4:])
    elif mode == "publish":
        publish(endpoint, key, sys.argv[4], int(sys.argv[5]))
    else:
        sys.exit(f"unknown mode {mode}")
