"""The lazy reader against the reference reader (mcap library, protobuf
decoding of every message): equal bits on every topic, fewer bytes read."""

import numpy as np
import pytest

from rubsim import Dataset, Recording, reference, truth_path


def _bits_equal(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _check(path):
    ref = reference.load(path, validate_crcs=True)
    with Recording(path) as rec:
        accel = rec.accel()
        measured_bytes = rec.bytes_read
        size = rec.file_bytes
        assert list(accel) == list(ref.accel)
        for name, x in accel.items():
            assert _bits_equal(x, ref.accel[name].samples), name
            assert _bits_equal(rec.envelope(f"/accel/{name}"), ref.envelopes[f"/accel/{name}"].samples)
        for name, x in rec.truth().items():
            assert _bits_equal(x, ref.truth[name].samples), name
        for spool, t in rec.tach().items():
            assert _bits_equal(t, ref.tach[spool])
        for spool, rpm in rec.speeds().items():
            assert _bits_equal(rpm, ref.speeds[spool].samples)
        assert _bits_equal(rec.rub_state(), ref.rub_state.samples)
        events = rec.rub_events()
        assert len(events) == len(ref.rub_events) > 0
        for e, r in zip(events, ref.rub_events):
            assert tuple(e) == tuple(r[k] for k in ("start_s", "end_s", "blade", "peak_force_n", "peak_penetration_m"))
        assert rec.rub_log() == [(t, m.message) for t, m in ref.rub_log]
        assert rec.label == ref.label and rec.parameters == ref.parameters
        assert rec.scenario == ref.scenario and rec.info == ref.info
    return measured_bytes, size


def test_measured_and_truth_files_read_like_the_reference(dataset):
    ds = Dataset(dataset)
    rub = [k for k in range(len(ds)) if ds.labels["rub"][k]]
    measured_bytes, measured_size = _check(ds.path(rub[0]))
    # The accelerometer blocks only: 4 x 25 blocks of 256 float32 samples
    # (~1 kB each) out of a file that also holds envelopes, tach and speeds.
    print(f"accel of {ds.path(rub[0])}: {measured_bytes} of {measured_size} bytes read")
    assert measured_bytes < 0.75 * measured_size


def test_complete_file_reads_like_the_reference(complete):
    _check(complete)


def test_a_truth_sidecar_opened_alone_is_refused_by_name(dataset):
    ds = Dataset(dataset)
    sidecar = truth_path(ds.path(0))
    with pytest.raises(ValueError, match="a truth sidecar; open its measured recording"):
        Recording(sidecar)
