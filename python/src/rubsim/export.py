"""Exports a rubsim dataset to Parquet, one file per split, laid out so
that the HuggingFace ``datasets`` library loads it:

    OUT/data/<split>.parquet   one row per recording
    OUT/README.md              dataset card (YAML ``configs`` naming the files)

>>> to_parquet("data/", "data_parquet/")              # doctest: +SKIP
>>> import datasets
>>> hf = datasets.load_dataset("data_parquet/")       # or "parquet", data_files=...

Columns: the manifest labels (``index``, ``split``, ``build``, ``class``,
``class_id``, ``rub``, ``severity_grade``, ``incursion_depth_um`` µm,
``peak_contact_force_n`` N, ``peak_penetration_m`` m, ``blades_touched``,
``contact_duty_fraction`` 1, ``revolution_fraction`` 1,
``contact_arc_deg`` degrees, ``impacts_per_revolution`` 1,
``onset_time_s`` s, ``first_contact_s`` s, ``fault_draw``,
``clipped_samples``, ``seed``), every parameter as ``param.<name>`` (float64, null where it
does not apply to the class), ``accel.<channel>`` (the float32 samples,
m/s^2, a fixed-size list) and ``rub_state`` (uint8 contact flag per
sample). The Parquet file's metadata holds the sample rate
(``rubsim.sample_rate_hz``) and the channel order. Samples are stored
bit-exact (zstd, lossless). As a script:
``python -m rubsim.export DIR OUT``.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from .dataset import CLASSES, SPLITS, Dataset

# Recordings per row group, read and written at a time (memory stays at
# about one row group): 16 x 4 x 51200 float32 = 13 MB.
ROW_GROUP = 16


def _table(ds: Dataset, sample_rate_hz: float):
    import pyarrow as pa

    x = ds.accel()
    s = x.shape[2]
    # NaN (not applicable: a parameter of another class, no onset) -> null
    columns = {k: pa.array(v, mask=np.isnan(v)) if v.dtype.kind == "f" else pa.array(v)
               for k, v in ds.labels.items()}
    for k, v in ds.parameters.items():
        columns[f"param.{k}"] = pa.array(v, mask=np.isnan(v))
    for c, name in enumerate(ds.channels):
        flat = pa.array(np.ascontiguousarray(x[:, c, :]).reshape(-1))
        columns[f"accel.{name}"] = pa.FixedSizeListArray.from_arrays(flat, s)
    state = ds.rub_state()
    columns["rub_state"] = pa.FixedSizeListArray.from_arrays(pa.array(state.reshape(-1)), state.shape[1])
    meta = {
        "rubsim.sample_rate_hz": repr(sample_rate_hz),
        "rubsim.channels": ",".join(ds.channels),
        "rubsim.units": ("accel m/s^2; incursion_depth_um um; peak_contact_force_n N; peak_penetration_m m; "
                         "contact_arc_deg deg; onset_time_s s; first_contact_s s; rub_state 1"),
    }
    return pa.table(columns).replace_schema_metadata(meta)


def to_parquet(directory, out, row_group: int = ROW_GROUP) -> list:
    """Writes ``out/data/<split>.parquet`` for every non-empty split and the
    dataset card ``out/README.md``, ``row_group`` recordings at a time;
    returns the Parquet paths."""
    import pyarrow.parquet as pq

    os.makedirs(os.path.join(out, "data"), exist_ok=True)
    written = []
    for split in SPLITS:
        ds = Dataset(directory, split)
        if len(ds) == 0:
            continue
        path = os.path.join(out, "data", f"{split}.parquet")
        rate, writer = ds.sample_rate_hz, None
        try:
            for first in range(0, len(ds), row_group):
                table = _table(ds.select(range(first, min(first + row_group, len(ds)))), rate)
                if writer is None:
                    writer = pq.ParquetWriter(path, table.schema, compression="zstd",
                                              write_statistics=["index", "build", "class", "split"])
                writer.write_table(table)
        finally:
            if writer is not None:
                writer.close()
        written.append((split, path))
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write(_card(Dataset(directory), [s for s, _ in written]))
    return [p for _, p in written]


def _card(ds: Dataset, splits) -> str:
    files = "".join(f"  - split: {s}\n    path: data/{s}.parquet\n" for s in splits)
    return f"""---
configs:
- config_name: default
  data_files:
{files}---

# rubsim dataset `{ds.info.get("name", os.path.basename(os.path.abspath(ds.directory)))}`

Synthetic blade-casing rub vibration recordings of a dual-rotor aero engine
(rubsim {ds.info.get("rubsim_version", "")}), {len(ds)} recordings, one row each,
split by engine build (no build is in two splits).

- `accel.<channel>`: accelerometer samples, float32, m/s^2, at
  {ds.sample_rate_hz if len(ds) else 0} Hz; channels {", ".join(ds.channels)}.
- `rub_state`: 1 while a blade touches the casing, per sample.
- `class` / `class_id`: {", ".join(f"{i} {c}" for i, c in enumerate(CLASSES))}.
- `rub`: 1 for the rub classes, 0 for healthy and the faults that look
  like rub.
- regression targets: `incursion_depth_um` (µm), `peak_contact_force_n` (N),
  `peak_penetration_m` (m), `blades_touched`, `contact_duty_fraction`,
  `revolution_fraction`, `contact_arc_deg` (degrees),
  `impacts_per_revolution`, `onset_time_s` (s, null without closure),
  `first_contact_s` (s), `severity_grade` (0-4).
- `param.<name>`: every drawn parameter, units in the name; null where it
  does not apply to the class.

```python
import datasets
ds = datasets.load_dataset("parquet", data_files={{s: f"data/{{s}}.parquet" for s in {list(splits)!r}}})
```
"""


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python -m rubsim.export DATASET_DIR OUT_DIR")
    for p in to_parquet(sys.argv[1], sys.argv[2]):
        print(f"wrote {p}")
