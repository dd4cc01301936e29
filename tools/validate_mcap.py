#!/usr/bin/env python3
"""Validate rubsim MCAP recordings with independent readers.

For each FILE (a complete recording, or a measured one: its truth sidecar
FILE.truth.mcap, if there, is validated with it):
  1. reads each file end to end with mcap's NonSeekingReader(validate_crcs=True),
     decoding every protobuf message with mcap_protobuf's DecoderFactory
     (via rubsim.reference.load_file, from the package in python/), and checks that log times never decrease in
     file order and that every channel holds the count its metadata declares;
  2. runs `pymcap-cli doctor --strict-message-order --format jsonl` on each
     file and fails on any error or warning finding (info findings are printed);
  3. with --out DIR, writes DIR/<file stem>/decoded.json (label, parameters,
     per-channel counts and sha256 of the little-endian array bytes) and the
     decoded arrays as raw little-endian files, so other tests can compare
     them bit for bit: <role>__<name>.f32 (accel, truth; m/s^2 or N),
     tach__<spool>.f64 (s), speed__<spool>.f64 (rpm), rub_state.u8 (0/1),
     rub_events.f64 (rows: start_s, end_s, blade, peak_force_n,
     peak_penetration_m).

Exit status 0 only if every file passed.
"""

import argparse
import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from rubsim import reference


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("files", nargs="+", metavar="FILE")
    parser.add_argument("--out", type=Path, help="write decoded arrays and decoded.json here")
    args = parser.parse_args()
    failed = 0
    for path in args.files:
        problems = validate(Path(path), args.out)
        for problem in problems:
            print(f"FAIL {path}: {problem}")
        failed += bool(problems)
    print(f"{len(args.files) - failed} passed, {failed} failed")
    return 1 if failed else 0


def validate(path: Path, out) -> list:
    problems = []
    counts = {}
    sidecar = Path(reference.truth_path(path))
    files = [path] + ([sidecar] if sidecar.exists() else [])
    for f in files:
        last = {"time": 0, "topic": None}

        def on_message(topic, log_time, last=last):
            counts[topic] = counts.get(topic, 0) + 1
            if log_time < last["time"]:
                problems.append(f"{f.name}: {topic}: log time {log_time} after {last['time']} ({last['topic']})")
            last["time"], last["topic"] = log_time, topic

        try:
            reference.load_file(f, validate_crcs=True, on_message=on_message)
        except Exception as exc:  # any reader failure is a validation failure
            return [f"reading {f.name}: {type(exc).__name__}: {exc}"]
        problems += doctor(f)
    try:
        rec = reference.load(path)
    except Exception as exc:
        return [f"reading: {type(exc).__name__}: {exc}"]
    if out is not None:
        dump(rec, counts, out / path.stem)
    if not problems:
        print(
            f"OK   {path}: {len(files)} file(s), {sum(counts.values())} messages on "
            f"{len(rec.channels)} channels, {len(rec.accel)} accel, {len(rec.truth)} truth, "
            f"{len(rec.rub_events)} rub events"
        )
    return problems


def doctor(path: Path) -> list:
    """Runs pymcap-cli doctor; returns its error and warning findings."""
    exe = Path(sys.executable).with_name("pymcap-cli")
    exe = str(exe) if exe.exists() else shutil.which("pymcap-cli")
    if exe is None:
        return ["pymcap-cli not found (run tools/python_env.sh)"]
    run = subprocess.run(
        [exe, "doctor", "--strict-message-order", "--format", "jsonl", str(path)],
        capture_output=True,
        text=True,
    )
    problems = []
    summary = None
    for line in run.stdout.splitlines():
        if not line.startswith("{"):
            continue
        record = json.loads(line)
        if record.get("type") == "summary":
            summary = record
        elif record.get("type") == "finding":
            text = f"doctor {record['severity']} {record['code']}: {record['message']}"
            if record["severity"] in ("error", "warning"):
                problems.append(text)
            else:
                print(f"     {path}: {text}")
    if summary is None:
        problems.append(f"doctor printed no summary (exit {run.returncode}): {run.stderr.strip()}")
    elif summary["errors"] or summary["warnings"]:
        problems.append(f"doctor: {summary['errors']} errors, {summary['warnings']} warnings")
    if run.returncode != 0:
        problems.append(f"doctor exited {run.returncode}: {run.stderr.strip()}")
    return problems


def dump(rec, counts: dict, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    arrays = {}
    for role, group in (("accel", rec.accel), ("truth", rec.truth)):
        for name, signal in group.items():
            arrays[f"{role}__{name}.f32"] = signal.samples.astype("<f4")
    for spool, times in rec.tach.items():
        arrays[f"tach__{spool}.f64"] = times.astype("<f8")
    for spool, speed in rec.speeds.items():
        arrays[f"speed__{spool}.f64"] = speed.samples.astype("<f8")
    arrays["rub_state.u8"] = rec.rub_state.samples.astype(np.uint8)
    fields = ("start_s", "end_s", "blade", "peak_force_n", "peak_penetration_m")
    arrays["rub_events.f64"] = np.array([[e[k] for k in fields] for e in rec.rub_events], dtype="<f8")
    files = {}
    for name, array in arrays.items():
        data = array.tobytes()
        (out / name).write_bytes(data)
        files[name] = {"values": int(array.size), "sha256": hashlib.sha256(data).hexdigest()}
    decoded = {
        "start_time_ns": rec.start_time_ns,
        "info": rec.info,
        "label": rec.label,
        "parameters": rec.parameters,
        "scenario": rec.scenario,
        "message_counts": counts,
        "channels": rec.channels,
        "files": files,
    }
    (out / "decoded.json").write_text(json.dumps(decoded, indent=1, sort_keys=True))


if __name__ == "__main__":
    sys.exit(main())
