"""Synthetic manifests and built-suite folders for tests that need no rubsim."""

import json
from pathlib import Path


def manifest_rows(builds=40, per_build=2):
    """Rows shaped like rubsim's manifest: class alternates healthy / rub,
    a per-build speed and noise, per-recording grades."""
    rows = []
    for b in range(builds):
        for k in range(per_build):
            i = b * per_build + k
            rub = (i % 2) == 1
            rows.append({
                "index": i, "path": f"rec_{i:06d}.mcap", "build": b,
                "class": ("rub_multi_point" if b % 3 == 0 else "rub_single_point") if rub else "healthy",
                "severity_grade": (1 + b % 4) if rub else 0,
                "peak_penetration_m": 1e-3 * (1 + b % 5) if rub else 0.0,
                "parameters": {"operating.build_speed_rpm": 2100.0 + 13.0 * ((b * 7) % builds),
                               "sensor.a.noise_density_ug_per_rthz": 10.0 + (b * 11) % builds,
                               "sensor.b.noise_density_ug_per_rthz": 12.0 + (b * 5) % builds,
                               "rub.stiffness_n_per_m1.5": 1e7 if rub else None},
            })
    return rows


def built_suite(folder, rows=None):
    """A built-suite folder (suite.json, tasks.csv, data/manifest.jsonl) with
    the tasks detection/iid (binary), fault_type/iid (multiclass) and
    depth/iid (regression), builds with an even number testing."""
    folder = Path(folder)
    (folder / "data").mkdir(parents=True, exist_ok=True)
    rows = rows or manifest_rows()
    (folder / "data" / "manifest.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    lines = ["task,id,build,role,target"]
    for r in rows:
        role = "test" if r["build"] % 2 == 0 else "train"
        rid = r["path"][:-5]
        lines.append(f"detection/iid,{rid},{r['build']},{role},{int(r['class'] != 'healthy')}")
        lines.append(f"fault_type/iid,{rid},{r['build']},{role},{r['class']}")
        if r["class"] != "healthy":
            lines.append(f"depth/iid,{rid},{r['build']},{role},{r['peak_penetration_m']!r}")
    (folder / "tasks.csv").write_text("\n".join(lines) + "\n")
    classes = sorted({r["class"] for r in rows})
    task = {"positive": [], "include_classes": [], "unit": ""}
    suite = {
        "suite": "fake", "tasks": {
            "detection/iid": {**task, "task": "detection", "split": "iid", "kind": "binary", "label": "class",
                              "classes": ["0", "1"], "positive": ["rub_*"]},
            "fault_type/iid": {**task, "task": "fault_type", "split": "iid", "kind": "multiclass",
                               "label": "class", "classes": classes},
            "depth/iid": {**task, "task": "depth", "split": "iid", "kind": "regression",
                          "label": "peak_penetration_m", "classes": [], "unit": "m"},
        },
        "bootstrap": {"resamples": 50, "seed": 1},
        "suite_file": "fake.toml", "manifest_sha256": "0" * 64, "published_manifest_sha256": None,
        "manifest_matches_published": None, "tasks_sha256": "1" * 64, "features_sha256": "2" * 64,
        "dataset_identity": {"name": "fake", "seed": 1, "count": len(rows), "rubsim_version": "0"},
        "classes": {c: sum(r["class"] == c for r in rows) for c in classes}, "skipped_splits": {}, "counts": {},
        "report": {"severity_label": "severity_grade", "snr_parameter": "sensor.*.noise_density_ug_per_rthz"},
    }
    (folder / "suite.json").write_text(json.dumps(suite))
    return rows
