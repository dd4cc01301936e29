"""Labels, parameters, window labels, tach and the command line of
``rubsim.dataset``."""

import json
import subprocess
import sys

import numpy as np

from rubsim import Dataset, reference
from rubsim.dataset import read_manifest


def test_labels_and_parameters_follow_the_manifest(dataset):
    rows = read_manifest(dataset)
    ds = Dataset(dataset)
    for key in ("peak_contact_force_n", "peak_penetration_m", "contact_duty_fraction",
                "impacts_per_revolution", "severity_grade", "build", "index"):
        assert ds.labels[key].tolist() == [r[key] for r in rows], key
    assert ds.labels["peak_contact_force_n"].dtype == np.float64
    healthy = ds.labels["class"] == "healthy"
    rub = ds.labels["rub"] == 1
    assert healthy.any() and rub.any()
    assert (rub == np.char.startswith(ds.labels["class"].astype(str), "rub_")).all()
    # only a rub has blade-casing contact (a confuser has none)
    assert (ds.labels["peak_contact_force_n"][~rub] == 0).all()
    assert (ds.labels["peak_contact_force_n"][rub] > 0).all()
    assert (ds.labels["incursion_depth_um"][rub] > 0).all()
    # a rub-only parameter is null in the manifest for healthy rows: NaN here
    rub_only = [k for k, v in ds.parameters.items() if np.isnan(v).any()]
    assert rub_only
    for k in rub_only:
        assert np.isnan(ds.parameters[k][healthy]).all(), k


def test_window_labels_come_from_the_rub_state(dataset):
    ds = Dataset(dataset)
    w = ds.windows(1024, 512)
    state = ds.rub_state()
    for m in range(0, len(w.x), 7):
        k, s = w.file_of[m], w.start[m]
        assert w.labels["contact_fraction"][m] == state[k, s : s + 1024].mean()
        assert w.labels["class"][m] == ds.labels["class"][k]
    # duty over the whole record is the manifest's contact_duty_fraction
    assert np.allclose(state.mean(axis=1), ds.labels["contact_duty_fraction"], atol=1e-12)
    assert w.labels["in_contact"][ds.labels["rub"][w.file_of] == 0].sum() == 0


def test_tach_equals_the_reference(dataset):
    ds = Dataset(dataset)
    ref = reference.load(ds.path(0))
    for spool, t in ds.tach()[0].items():
        assert t.tobytes() == ref.tach[spool].tobytes() and len(t) > 0


def test_command_line_digest(dataset):
    out = subprocess.run([sys.executable, "-m", "rubsim.dataset", str(dataset), "--digest",
                          "--window", "4096", "2048"], capture_output=True, text=True, check=True)
    lines = [json.loads(l) for l in out.stdout.splitlines()]
    assert len(lines) == len(read_manifest(dataset)) + 1
    assert lines[-1]["shape"] == [2 * (len(lines) - 1), 4, 4096]


def test_a_class_this_package_does_not_know_is_named(dataset, tmp_path):
    # A dataset of a newer rubsim with a class the package lacks: refused
    # naming the manifest and the class, not an IndexError later.
    import pytest

    (tmp_path / "dataset.json").write_text((dataset / "dataset.json").read_text())
    rows = read_manifest(dataset)
    rows[0]["class"] = "rub_spiral"
    (tmp_path / "manifest.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    with pytest.raises(ValueError, match=r"manifest\.jsonl: class 'rub_spiral': allowed: healthy"):
        Dataset(tmp_path)
