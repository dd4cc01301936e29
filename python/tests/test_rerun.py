"""The Rerun export round-trips: one entity per channel on the ``time``
timeline, samples bit-equal to the MCAP's, every contact event, a blueprint."""

import numpy as np
import rerun as rr

from rubsim import Recording
from rubsim.rerun import to_rrd


def _columns(path):
    """entity -> (times ns, values) over all chunks, sorted by time."""
    parts = {}
    for chunk in rr.chunk.RrdReader(path).stream():
        batch = chunk.to_record_batch()
        if "time" not in batch.schema.names:
            continue
        name = next(n for n in batch.schema.names if n.endswith(":scalars") or n.endswith(":text"))
        times = batch.column("time").cast("int64").to_numpy()
        values = batch.column(name).flatten().to_numpy(zero_copy_only=False)
        parts.setdefault(chunk.entity_path, []).append((times, values))
    out = {}
    for entity, chunks in parts.items():
        times = np.concatenate([t for t, _ in chunks])
        values = np.concatenate([v for _, v in chunks])
        order = np.argsort(times, kind="stable")
        out[entity] = (times[order], values[order])
    return out


def test_rrd_round_trip(complete, tmp_path):
    out = tmp_path / "rec.rrd"
    to_rrd(complete, out)
    got = _columns(out)
    assert rr.chunk.RrdReader(out).blueprints(), "no blueprint in the file"
    with Recording(complete) as rec:
        accel = rec.accel()
        for name, x in accel.items():
            times, values = got[f"/accel/{name}"]
            assert len(values) == len(x)
            # rerun stores float64; back to float32 every bit is the MCAP's
            assert values.astype(np.float32).tobytes() == x.tobytes(), name
            rate = rec.sample_rate_hz(f"/accel/{name}")
            assert times[1] - times[0] == round(1e9 / rate)
            assert times[0] == rec.start_time_ns
        for spool, rpm in rec.speeds().items():
            assert got[f"/speed/{spool}"][1].tobytes() == rpm.tobytes()
        events = rec.rub_events()
        times, text = got["/rub/events"]
        assert len(text) == len(events) > 0
        assert all(f"blade {e['blade']} " in t for e, t in zip(events, text))
        assert got["/rub/contact"][1].astype(np.uint8).tobytes() == rec.rub_state().tobytes()
    entities = {e for e in got if e.startswith("/accel/")}
    assert entities == {f"/accel/{n}" for n in accel}
