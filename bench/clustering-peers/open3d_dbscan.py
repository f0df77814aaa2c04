"""Open3D's PointCloud.cluster_dbscan as a worker for the clustering-peers binary.

    OMP_NUM_THREADS=T python open3d_dbscan.py   (commands on stdin, one reply line each)

The same protocol as sklearn_dbscan.py, with one variant per process, named after its
thread count ("1-threads", "2-threads"): Open3D runs its neighbour search on OpenMP threads, and
OpenMP reads OMP_NUM_THREADS once, at import. The binary starts one worker per count.

    load PATH EPS MIN_PTS    PATH: n x 3 little-endian float32 (x, y, z)    -> "ok N"
    labels VARIANT PREFIX    one clustering; writes PREFIX.labels.i32 (-1 = noise) -> "ok"
    time VARIANT K WARM      K calls back to back, each timed with time.perf_counter,
                             after one untimed call if WARM is 1      -> K seconds
    versions                                                                 -> JSON

Semantics, from Open3D's PointCloudCluster.cpp (0.19/0.20): a point is core when its
radius search (itself included) returns at least min_points points, so min_points is our
min_pts; clusters are expanded from seeds in index order and a border point keeps the
first cluster that reached it, as in scikit-learn. The radius test is strict (nanoflann:
squared distance < eps²) where ours is <= eps: the binary passes points on the 2^-8 m
grid with eps 0.2, where no pair is within 1.7e-5 m of eps, so that cannot matter.
Only cluster_dbscan is inside the clock; the PointCloud (float64, as Open3D stores
points; float32 values convert exactly) is built once at load.
"""

import json
import os
import sys
import time

import numpy as np
import open3d as o3d

THREADS = os.environ.get("OMP_NUM_THREADS", str(os.cpu_count()))
VARIANT = f"{THREADS}-threads"


def reply(text: str) -> None:
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def main() -> None:
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    cloud, eps, min_pts = None, None, None

    def cluster() -> np.ndarray:
        return np.asarray(cloud.cluster_dbscan(eps=eps, min_points=min_pts, print_progress=False))

    for line in sys.stdin:
        cmd, *args = line.split()
        if cmd in ("labels", "time") and args[0] != VARIANT:
            reply(f"error: this worker runs variant {VARIANT!r}, not {args[0]!r}")
        elif cmd == "load":
            xyz = np.fromfile(args[0], dtype="<f4").reshape(-1, 3).astype(np.float64)
            cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz))
            eps, min_pts = float(args[1]), int(args[2])
            reply(f"ok {len(xyz)}")
        elif cmd == "labels":
            cluster().astype("<i4").tofile(f"{args[1]}.labels.i32")
            reply("ok")
        elif cmd == "time":
            count, warm = int(args[1]), args[2] == "1"
            if warm:
                cluster()
            times = []
            for _ in range(count):
                t0 = time.perf_counter()
                labels = cluster()
                times.append(time.perf_counter() - t0)
                del labels
            reply(" ".join(repr(t) for t in times))
        elif cmd == "versions":
            reply(json.dumps({"library": f"Open3D {o3d.__version__}", "variants": [VARIANT]}))
        else:
            reply(f"error: unknown command {cmd!r}")


if __name__ == "__main__":
    main()
