#!/usr/bin/env python3
"""Calibrate the gaps of the default DRBC model against the paper's Table 2.

The paper (Wang et al. 2019) does not give the inner-shaft diameter, the
outer-shaft bore or the axial position of disk 2. This script scans them on
a grid, solves the undamped modes at rest with `rubsim modes --json`, and
ranks the variants by the largest relative error of the first four natural
frequencies against Table 2 (48.6424, 123.6543, 221.7833, 306.6804 Hz). For
the best variants it also reports the inner-spool forward critical speeds
against Fig. 8 (3112, 7894, 13702 rpm).

Usage: python3 tools/calibrate_drbc.py [--rubsim target/release/rubsim]
Only the standard library is needed.
"""
import argparse
import itertools
import json
import re
import subprocess
import tempfile
from pathlib import Path

TABLE2_HZ = [48.6424, 123.6543, 221.7833, 306.6804]
FIG8_RPM = [3112.0, 7894.0, 13702.0]
MODEL = Path(__file__).resolve().parent.parent / "scenarios/models/drbc.toml"


def variant(text, shaft, bore, disk2):
    """The default model with the three gap values replaced."""
    text = re.sub(r"(name = \"inner_rotor\".*?outer_diameter = )[0-9.]+", rf"\g<1>{shaft}", text, flags=re.S)
    text = re.sub(r"(name = \"outer_rotor\".*?inner_diameter = )[0-9.]+", rf"\g<1>{bore}", text, flags=re.S)
    text = re.sub(r"(name = \"disk2\".*?node = )[0-9]+", rf"\g<1>{disk2}", text, flags=re.S)
    return text


def run(rubsim, path, *args):
    out = subprocess.run([rubsim, *args, str(path), "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def frequencies(rubsim, path):
    """First four distinct natural frequencies at rest (each is a pair)."""
    modes = run(rubsim, path, "modes", "--count", "8", "--full")["modes"]
    return [modes[2 * k]["frequency_hz"] for k in range(4)]


def critical(rubsim, path, ratio):
    d = run(rubsim, path, "campbell", "--ratio", str(ratio), "--to", "15000", "--steps", "60")
    return [c["speed_rpm"] for c in d["critical_speeds"] if c["excitation"] == "inner1x" and c["whirl"] == "forward"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rubsim", default="target/release/rubsim")
    ap.add_argument("--ratio", type=float, default=1.6, help="speed ratio for the critical speeds")
    a = ap.parse_args()
    base = MODEL.read_text()
    shafts = [round(0.0178 + 0.0001 * k, 4) for k in range(9)]
    bores = [round(0.019 + 0.0005 * k, 4) for k in range(11)]
    disks = range(29, 35)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "variant.toml"
        for shaft, bore, disk2 in itertools.product(shafts, bores, disks):
            path.write_text(variant(base, shaft, bore, disk2))
            f = frequencies(a.rubsim, path)
            err = [100.0 * (x - t) / t for x, t in zip(f, TABLE2_HZ)]
            rows.append((max(abs(e) for e in err), shaft, bore, disk2, f, err))
        rows.sort()
        print("max|err| %  shaft(m) bore(m) disk2  frequencies (Hz) / errors (%)  critical speeds (rpm) / errors (%)")
        for worst, shaft, bore, disk2, f, err in rows[:8]:
            path.write_text(variant(base, shaft, bore, disk2))
            c = critical(a.rubsim, path, a.ratio)
            cerr = [100.0 * (x - t) / t for x, t in zip(c, FIG8_RPM)]
            print(f"{worst:9.2f}  {shaft:.4f}  {bore:.4f}  {disk2:5d}  "
                  + " ".join(f"{x:.2f}" for x in f) + " / " + " ".join(f"{e:+.2f}" for e in err)
                  + "  " + " ".join(f"{x:.0f}" for x in c) + " / " + " ".join(f"{e:+.2f}" for e in cerr))


if __name__ == "__main__":
    main()
