#!/usr/bin/env python3
"""BENCHMARKS.md "Python loading": the accelerometers of a dataset loaded
by the lazy loader (``rubsim.Dataset.accel``) and by the previous loader,
side by side in one run, each in its own process, REPEAT times
interleaved; prints time, peak memory and bytes read.

The previous loader is ``tools/rubsim_dataset.py``'s ``load`` as it was
before the package: for each manifest row, optionally the sha256 of the
file, then the whole-file reader (now ``rubsim.reference.load``, the same
code with the format-3 roles) on the measured file and its truth sidecar,
every message of every topic decoded with the protobuf library, then the
accelerometers stacked. Usage:

    python tools/bench_python_load.py DATASET_DIR [--repeat 3]
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np


def previous(directory, verify):
    """The loop of the previous ``rubsim_dataset.load`` (accelerometers only)."""
    import hashlib

    from rubsim import reference
    from rubsim.dataset import read_info, read_manifest

    info = read_info(directory)
    channels = [s["name"] for s in info["scenario"]["sensors"]]
    arrays = []
    for row in read_manifest(directory):
        path = os.path.join(directory, row["path"])
        if verify:
            with open(path, "rb") as f:
                assert hashlib.sha256(f.read()).hexdigest() == row["sha256"]
        rec = reference.load(path)
        arrays.append(np.stack([rec.accel[name].samples for name in channels]))
    return np.stack(arrays), None


def lazy(directory, verify):
    from rubsim import Dataset
    from rubsim import recording as rec_module

    read = [0, 0]
    original = rec_module.Recording.close

    def close(self):  # count what every recording read before closing it
        read[0] += self.bytes_read
        read[1] += self.file_bytes
        original(self)

    rec_module.Recording.close = close
    x = Dataset(directory, verify=verify).accel()
    return x, read


def child(which, directory, verify):
    import rubsim.reference  # noqa: F401  imports before the baseline
    from rubsim import Dataset  # noqa: F401

    # Peak resident memory grown by the load (tracemalloc would slow the
    # previous loader's many small protobuf objects several-fold).
    rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    started = time.perf_counter()
    x, read = (previous if which == "previous" else lazy)(directory, verify)
    seconds = time.perf_counter() - started
    rss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(json.dumps({"which": which, "seconds": seconds, "array_bytes": x.nbytes,
                      "rss_growth": rss_after - rss_before,
                      "bytes_read": read[0] if read else None,
                      "file_bytes": read[1] if read else None,
                      "checksum": float(np.abs(x).sum(dtype=np.float64))}))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("directory")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--verify", action="store_true", help="check every file's sha256 too")
    p.add_argument("--child", choices=["previous", "lazy"], help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.child:
        return child(a.child, a.directory, a.verify)
    results = {"previous": [], "lazy": []}
    for _ in range(a.repeat):
        for which in results:
            args = [sys.executable, __file__, a.directory, "--child", which] + (["--verify"] if a.verify else [])
            out = subprocess.run(args, capture_output=True, text=True, check=True)
            results[which].append(json.loads(out.stdout))
    sums = {r["checksum"] for rs in results.values() for r in rs}
    assert len(sums) == 1, f"loaders disagree: {sums}"
    for which, rs in results.items():
        t = sorted(r["seconds"] for r in rs)
        r = rs[0]
        line = (f"{which:8} {len(rs)} runs: median {t[len(t) // 2]:.3f} s (min {t[0]:.3f}, max {t[-1]:.3f}); "
                f"arrays {r['array_bytes'] / 1e6:.1f} MB, peak RSS growth {max(x['rss_growth'] for x in rs) / 1e6:.1f} MB "
                f"({max(x['rss_growth'] for x in rs) / r['array_bytes']:.2f}x the arrays)")
        if r["bytes_read"] is not None:
            line += f"; read {r['bytes_read'] / 1e6:.1f} MB of {r['file_bytes'] / 1e6:.1f} MB opened"
        print(line)
    med = {w: sorted(x["seconds"] for x in rs)[len(rs) // 2] for w, rs in results.items()}
    print(f"speed-up {med['previous'] / med['lazy']:.1f}x")


if __name__ == "__main__":
    main()
