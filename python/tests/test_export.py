"""The Parquet export loads with pyarrow, pandas and HuggingFace
``datasets`` and equals the MCAP arrays bit for bit; labels and
parameters (null = not applicable) match the manifest."""

import math

import datasets
import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from rubsim import Dataset
from rubsim.export import to_parquet


def test_parquet_equals_the_mcap_arrays(dataset, tmp_path):
    # row groups of 3 recordings: several per split, the last one short
    paths = to_parquet(dataset, tmp_path, row_group=3)
    assert [p.rsplit("/", 1)[1] for p in paths] == ["train.parquet", "validation.parquet"]
    for split, path in zip(("train", "validation"), paths):
        ds = Dataset(dataset, split)
        x, state = ds.accel(), ds.rub_state()
        table = pq.read_table(path)
        assert table.num_rows == len(ds)
        assert pq.ParquetFile(path).metadata.num_row_groups == -(-len(ds) // 3)
        for c, name in enumerate(ds.channels):
            col = table.column(f"accel.{name}").combine_chunks()
            got = col.flatten().to_numpy().reshape(len(ds), -1)
            assert got.dtype == np.float32 and got.tobytes() == np.ascontiguousarray(x[:, c]).tobytes()
        assert table.column("rub_state").combine_chunks().flatten().to_numpy().tobytes() == state.tobytes()
        for k, v in ds.labels.items():
            # NaN labels (no onset) are null in the table
            want = [None if isinstance(e, float) and math.isnan(e) else e for e in v.tolist()]
            assert table.column(k).to_pylist() == want, k
        frame = pd.read_parquet(path)
        for k, v in ds.parameters.items():
            got = frame[f"param.{k}"].to_numpy(dtype=float, na_value=np.nan)
            assert np.array_equal(got, v, equal_nan=True), k
        for row, (_, r) in zip(ds.rows, frame.iterrows()):
            for k, v in row["parameters"].items():
                assert (v is None and math.isnan(r[f"param.{k}"])) or r[f"param.{k}"] == v
        assert float(table.schema.metadata[b"rubsim.sample_rate_hz"]) == ds.sample_rate_hz


def test_huggingface_datasets_loads_the_export(dataset, tmp_path):
    to_parquet(dataset, tmp_path)
    hf = datasets.load_dataset(str(tmp_path), cache_dir=str(tmp_path / "cache"))
    assert set(hf) == {"train", "validation"}
    ds = Dataset(dataset, "train")
    x = ds.accel()
    train = hf["train"].with_format("numpy")
    name = ds.channels[0]
    got = np.stack(train[f"accel.{name}"])
    assert got.astype(np.float32).tobytes() == np.ascontiguousarray(x[:, 0]).tobytes()
    assert list(train["peak_contact_force_n"]) == ds.labels["peak_contact_force_n"].tolist()
