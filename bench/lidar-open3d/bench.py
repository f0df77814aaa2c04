"""open3d vs node-lidar-seg on the same 120k-point frame, one table.

    python bench.py FRAME.bin RUST_BENCH_BINARY [--runs N]

FRAME.bin is a KITTI velodyne frame (little-endian float32 x, y, z, intensity), written by
`cargo run --release -p node-lidar-seg --example write_bench_frame`. open3d runs
voxel_down_sample(0.1) -> segment_plane(0.15, 3, 100) -> cluster_dbscan(0.3, 10), each
stage timed with time.perf_counter (loading and numpy conversion outside the clock); then
RUST_BENCH_BINARY (the `bench_frame` example) times the same stages on the same file and
prints its line in the same format. Both lines are printed, then a markdown table.
Medians over N runs, after one untimed warm-up run each. If open3d cannot be imported,
only the Rust line is printed, with the reason.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time

import numpy as np

# One thread, as our pipeline has: open3d's DBSCAN and voxel grid use OpenMP otherwise.
# Set before open3d is imported; OMP_NUM_THREADS=2 python bench.py ... overrides it.
os.environ.setdefault("OMP_NUM_THREADS", "1")


def open3d_line(path: str, runs: int) -> str:
    import open3d as o3d

    xyz = np.fromfile(path, dtype="<f4").reshape(-1, 4)[:, :3].astype(np.float64)
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz))
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    times = {"voxel": [], "ground": [], "cluster": [], "total": []}
    for run in range(runs + 1):
        t0 = time.perf_counter()
        down = cloud.voxel_down_sample(0.1)
        t1 = time.perf_counter()
        _, inliers = down.segment_plane(distance_threshold=0.15, ransac_n=3, num_iterations=100)
        rest = down.select_by_index(inliers, invert=True)
        t2 = time.perf_counter()
        labels = np.asarray(rest.cluster_dbscan(eps=0.3, min_points=10))
        t3 = time.perf_counter()
        if run > 0:
            for key, value in zip(times, (t1 - t0, t2 - t1, t3 - t2, t3 - t0)):
                times[key].append(value * 1e3)
        sizes = (len(down.points), len(rest.points), int(labels.max()) + 1 if len(labels) else 0)
    medians = " ".join(f"{key}_ms={statistics.median(v):.2f}" for key, v in times.items())
    return (
        f"open3d-{o3d.__version__}-omp{os.environ['OMP_NUM_THREADS']} points={len(xyz)} voxels={sizes[0]} non_ground={sizes[1]} "
        f"clusters={sizes[2]} runs={runs} {medians}"
    )


def parse(line: str) -> tuple[str, dict[str, str]]:
    name, *fields = line.split()
    return name, dict(field.split("=", 1) for field in fields)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("frame")
    parser.add_argument("rust_binary")
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args()
    lines = []
    try:
        lines.append(open3d_line(args.frame, args.runs))
    except ImportError as e:
        print(f"open3d is not available ({e}); timing the Rust side only", file=sys.stderr)
    rust = subprocess.run([args.rust_binary, args.frame, str(args.runs)], check=True, capture_output=True, text=True)
    lines.append(rust.stdout.strip())
    for line in lines:
        print(line)
    columns = ["voxels", "non_ground", "clusters", "voxel_ms", "ground_ms", "cluster_ms", "total_ms"]
    print()
    print("| implementation | " + " | ".join(columns) + " |")
    print("|---|" + "---:|" * len(columns))
    for line in lines:
        name, fields = parse(line)
        print(f"| {name} | " + " | ".join(fields[c] for c in columns) + " |")


if __name__ == "__main__":
    main()
