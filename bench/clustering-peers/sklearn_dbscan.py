"""scikit-learn's DBSCAN as a worker for the clustering-peers binary.

    python sklearn_dbscan.py        (commands on stdin, one reply line each on stdout)

    load PATH EPS MIN_PTS    PATH: n x 3 little-endian float32 (x, y, z)    -> "ok N"
    labels VARIANT PREFIX    one fit; writes PREFIX.labels.i32, PREFIX.core.u8 -> "ok"
    time VARIANT K WARM      K fits back to back, each timed with time.perf_counter,
                             after one untimed fit if WARM is 1       -> K seconds
    versions                                                                 -> JSON

The binary interleaves `time` blocks with blocks of its own implementations' runs, so
every implementation sees the same machine load. Only `DBSCAN(...).fit(X)` is inside the clock:
not the loading, the float64 conversion, freeing the fitted model, or the pipe.
"""

import json
import sys
import time

import numpy as np
import sklearn
from sklearn.cluster import DBSCAN

# Variant name -> DBSCAN keyword arguments besides eps and min_samples.
VARIANTS = {
    "kd_tree-1": {"algorithm": "kd_tree", "n_jobs": 1},
    "default": {},  # algorithm="auto" (kd_tree for these 3-D inputs), n_jobs=None (one job)
    "kd_tree-all": {"algorithm": "kd_tree", "n_jobs": -1},  # queries on every core
}


def reply(text: str) -> None:
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def main() -> None:
    X, eps, min_pts = None, None, None
    for line in sys.stdin:
        cmd, *args = line.split()
        if cmd == "load":
            # float64 is scikit-learn's native dtype (its trees convert float32 anyway);
            # float32 values convert exactly.
            X = np.fromfile(args[0], dtype="<f4").reshape(-1, 3).astype(np.float64)
            eps, min_pts = float(args[1]), int(args[2])
            reply(f"ok {len(X)}")
        elif cmd == "labels":
            model = DBSCAN(eps=eps, min_samples=min_pts, **VARIANTS[args[0]]).fit(X)
            model.labels_.astype("<i4").tofile(f"{args[1]}.labels.i32")
            core = np.zeros(len(X), dtype=np.uint8)
            core[model.core_sample_indices_] = 1
            core.tofile(f"{args[1]}.core.u8")
            reply("ok")
        elif cmd == "time":
            kwargs, count, warm = VARIANTS[args[0]], int(args[1]), args[2] == "1"
            if warm:  # one untimed fit first, as in the binary's blocks
                DBSCAN(eps=eps, min_samples=min_pts, **kwargs).fit(X)
            times = []
            for _ in range(count):
                t0 = time.perf_counter()
                model = DBSCAN(eps=eps, min_samples=min_pts, **kwargs).fit(X)
                times.append(time.perf_counter() - t0)
                del model
            reply(" ".join(repr(t) for t in times))
        elif cmd == "versions":
            reply(json.dumps({"library": f"scikit-learn {sklearn.__version__}, numpy {np.__version__}",
                              "variants": list(VARIANTS)}))
        else:
            reply(f"error: unknown command {cmd!r}")


if __name__ == "__main__":
    main()
