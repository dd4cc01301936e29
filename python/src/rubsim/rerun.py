"""Converts a rubsim recording to a Rerun recording (``.rrd``) with a
blueprint, so that the Rerun viewer opens it with every accelerometer at
full rate on the ``time`` timeline, the rotor speeds, the contact state
and force and the contact events.

>>> to_rrd("rec_000005.mcap", "rec_000005.rrd")       # doctest: +SKIP

Entities: ``/accel/<name>`` (m/s^2), ``/truth/<name>`` (clean m/s^2,
force N; one view per unit), ``/speed/<spool>`` (rpm), ``/tach/<spool>`` (revolution count at
each pulse), ``/rub/contact`` (0/1 per sample), ``/rub/events`` (the ``/rub/log``
line of each contact, at its start). The timeline ``time`` is absolute
(ns since the Unix epoch), as in the MCAP. Needs ``rerun-sdk``. As a
script: ``python -m rubsim.rerun FILE.mcap OUT.rrd``.
"""

from __future__ import annotations

import sys

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from .recording import Recording


def _times(start_ns: int, n: int, rate_hz: float) -> np.ndarray:
    """Log times in ns, rounded as the MCAP writer rounds them."""
    return start_ns + np.round(np.arange(n) / rate_hz * 1e9).astype(np.int64)


def _scalars(stream, entity, times_ns, values, aggregation="MinMax"):
    """A time series on the ``time`` timeline; zoomed out, Rerun draws each
    pixel column's min and max (peak-hold, as the MCAP envelopes)."""
    stream.log(entity, rr.SeriesLines(aggregation_policy=aggregation), static=True)
    stream.send_columns(
        entity,
        indexes=[rr.TimeColumn("time", timestamp=times_ns.astype("datetime64[ns]"))],
        columns=rr.Scalars.columns(scalars=np.asarray(values, np.float64)),
    )


def blueprint(signal_views, truth: bool) -> rrb.Blueprint:
    """One time-series view per (group, unit) of signals on top; speeds,
    contact (with the truth) and the contact events below.
    ``signal_views``: [(title, [entity paths])]."""
    views = [rrb.TimeSeriesView(origin="/", contents=paths, name=title) for title, paths in signal_views]
    lower = [rrb.TimeSeriesView(origin="/speed", name="rotor speed (rpm)")]
    if truth:
        lower += [rrb.TimeSeriesView(origin="/rub/contact", name="in contact (1)"),
                  rrb.TextLogView(origin="/rub/events", name="contact events")]
    return rrb.Blueprint(rrb.Vertical(*views, rrb.Horizontal(*lower)), collapse_panels=True)


def _signal_views(rec, truth: bool):
    """[(title, entities)]: the accelerometers, then the truth signals by unit."""
    groups = {}
    roles = ("accel", "truth") if truth else ("accel",)
    for topic, meta in rec.channels(truth=truth).items():
        if meta.get("role") in roles:
            title = ("accelerometers" if meta["role"] == "accel" else "truth") + f" ({meta['unit']})"
            groups.setdefault(title, []).append(topic)
    return list(groups.items())


def to_rrd(path, out) -> None:
    """Writes the recording at ``path`` (with its truth sidecar, if there) to ``out``."""
    with Recording(path) as rec:
        truth = rec.has_truth
        stream = rr.RecordingStream("rubsim", recording_id=f"rubsim-{rec.info.get('index', path)}")
        stream.save(out, default_blueprint=blueprint(_signal_views(rec, truth), truth))
        start = rec.start_time_ns
        for name, x in rec.accel().items():
            rate = rec.sample_rate_hz(f"/accel/{name}")
            _scalars(stream, f"/accel/{name}", _times(start, len(x), rate), x)
        for spool, rpm in rec.speeds().items():
            _scalars(stream, f"/speed/{spool}", _times(start, len(rpm), rec.sample_rate_hz(f"/speed/{spool}")), rpm)
        for spool, pulses in rec.tach().items():
            times = start + np.round(pulses * 1e9).astype(np.int64)
            _scalars(stream, f"/tach/{spool}", times, np.arange(1, len(pulses) + 1))
        if truth:
            for name, x in rec.truth().items():
                rate = rec.sample_rate_hz(f"/truth/{name}")
                _scalars(stream, f"/truth/{name}", _times(start, len(x), rate), x)
            state = rec.rub_state()
            # any contact within a pixel column shows as 1
            _scalars(stream, "/rub/contact", _times(start, len(state), rec.sample_rate_hz("/rub/state")), state, "Max")
            log = rec.rub_log()
            if log:
                stream.send_columns(
                    "/rub/events",
                    indexes=[rr.TimeColumn("time", timestamp=np.array([t for t, _ in log], "datetime64[ns]"))],
                    columns=rr.TextLog.columns(text=[text for _, text in log], level=["WARN"] * len(log)),
                )
        stream.flush()
        stream.disconnect()


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python -m rubsim.rerun FILE.mcap OUT.rrd")
    to_rrd(sys.argv[1], sys.argv[2])
    print(f"wrote {sys.argv[2]}")
