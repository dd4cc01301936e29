"""``import rubsim`` never imports torch; ``rubsim.torch`` does and serves
(x, target) pairs. torch itself is not installed here (CI): a stub
``torch`` package on the path records the import and stands in for
``torch.utils.data.Dataset`` and ``torch.from_numpy``."""

import subprocess
import sys
import textwrap

STUB = textwrap.dedent('''
    import sys
    sys.stderr.write("stub torch imported\\n")
    class _Data:
        class Dataset:
            pass
    class utils:
        data = _Data
    def from_numpy(a):
        return ("tensor", a)
''')


def _run(tmp_path, code):
    (tmp_path / "torch").mkdir(exist_ok=True)
    (tmp_path / "torch" / "__init__.py").write_text(STUB)
    env_code = f"import sys; sys.path.insert(0, {str(tmp_path)!r})\n" + textwrap.dedent(code)
    return subprocess.run([sys.executable, "-c", env_code], capture_output=True, text=True, check=True)


def test_import_rubsim_does_not_import_torch(tmp_path):
    out = _run(tmp_path, """
        import rubsim, rubsim.dataset, rubsim.export, rubsim.recording
        print("torch" in sys.modules)
    """)
    assert out.stdout.strip() == "False" and "stub torch" not in out.stderr


def test_torch_dataset_serves_windows_and_targets(tmp_path, dataset):
    out = _run(tmp_path, f"""
        import numpy as np
        from rubsim import Dataset
        from rubsim.torch import TorchDataset
        ds = Dataset({str(dataset)!r})
        td = TorchDataset(ds, length=1024, hop=512, target="contact_fraction")
        w = ds.windows(1024, 512)
        assert len(td) == len(w.x) > 0
        for k in (0, len(td) // 2, len(td) - 1):
            (kind, x), y = td[k]
            assert kind == "tensor" and x.tobytes() == w.x[k].tobytes() and y == w.labels["contact_fraction"][k]
        whole = TorchDataset(ds)
        assert len(whole) == len(ds) and whole[1][1] == ds.labels["class_id"][1]
        print("ok", len(td))
    """)
    assert "stub torch imported" in out.stderr
    assert out.stdout.startswith("ok")
