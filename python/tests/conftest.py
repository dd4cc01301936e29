"""Fixtures: a small dataset and a complete recording made by the rubsim
binary (``$RUBSIM_BIN``, default ``target/release/rubsim`` of the
repository; ``cargo build --release`` first)."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def rubsim(*args):
    exe = os.environ.get("RUBSIM_BIN", str(ROOT / "target/release/rubsim"))
    if not Path(exe).exists():
        pytest.fail(f"no rubsim binary at {exe}: run `cargo build --release` (or set RUBSIM_BIN)")
    subprocess.run([exe, *map(str, args)], check=True, capture_output=True)


def short_scenario(dir: Path) -> Path:
    """scenarios/default.toml with 0.25 s recorded after 0.1 s settling."""
    lines = []
    for line in (ROOT / "scenarios/default.toml").read_text().splitlines():
        if line.startswith("settle ="):
            line = "settle = 0.1"
        elif line.startswith("duration ="):
            line = "duration = 0.25"
        lines.append(line)
    path = dir / "short.toml"
    path.write_text("\n".join(lines))
    return path


@pytest.fixture(scope="session")
def dataset(tmp_path_factory) -> Path:
    """8 recordings of the short default scenario (measured + truth files)."""
    dir = tmp_path_factory.mktemp("dataset")
    out = dir / "data"
    rubsim("generate", short_scenario(dir), "--out", out, "--count", 8, "--jobs", 2,
           "--split-ratios", "0.5,0.5,0")
    return out


@pytest.fixture(scope="session")
def complete(tmp_path_factory) -> Path:
    """Recording 11 (a single-point rub) as one complete file."""
    dir = tmp_path_factory.mktemp("complete")
    path = dir / "rec_11.mcap"
    rubsim("record", short_scenario(dir), "--index", 11, "--out", path, "--with-truth")
    return path
