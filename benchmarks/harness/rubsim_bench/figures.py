"""The report's figures (PNG, matplotlib's Agg backend): ROC curves, AUC by
severity grade and by sensor-noise tertile for binary tasks, confusion
matrices for multiclass tasks, predicted against true values for
regression tasks. One file per task (one panel per split) or per task and
split; names are returned for the report."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 110

# Unit suffixes of rubsim parameter names and how to print them.
UNITS = {"_ug_per_rthz": ("µg/√Hz", 1.0), "_m": ("mm", 1e3), "_rpm": ("rpm", 1.0), "_n": ("N", 1.0)}


def unit_of(name: str):
    """(printed unit, scale to apply) of a parameter or label name."""
    for suffix, (unit, scale) in UNITS.items():
        if name.endswith(suffix):
            return unit, scale
    return "", 1.0


def plain(name: str) -> str:
    """A label or parameter name for an axis: its unit suffix and dots off, underscores as spaces."""
    for suffix in UNITS:
        if name.endswith(suffix):
            name = name[: -len(suffix)]
    return name.rsplit(".", 1)[-1].replace("_", " ")


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def _panels(n):
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n + 0.6, 3.6), squeeze=False)
    return fig, axes[0]


def _save(fig, folder: Path, name: str) -> str:
    fig.tight_layout()
    fig.savefig(folder / name, dpi=DPI)
    plt.close(fig)
    return name


def binary_figures(folder: Path, task: str, per_split: dict, snr_label: str) -> list:
    """``per_split``: split -> {baseline: metrics}. ROC, AUC by grade, AUC by noise."""
    names = []
    splits = list(per_split)
    fig, axes = _panels(len(splits))
    for ax, split in zip(axes, splits):
        for baseline, m in per_split[split].items():
            ax.plot(m["roc"]["fpr"], m["roc"]["tpr"], label=f"{baseline} ({m['auc']['value']:.2f})")
        ax.plot([0, 1], [0, 1], color="0.7", lw=0.8, ls="--")
        ax.set(title=f"{task} / {split}", xlabel="false positive rate", ylabel="true positive rate",
               xlim=(0, 1), ylim=(0, 1.01))
        ax.legend(fontsize=7, loc="lower right", title="baseline (AUC)", title_fontsize=7)
    names.append(_save(fig, folder, f"roc_{_safe(task)}.png"))

    fig, axes = _panels(len(splits))
    for ax, split in zip(axes, splits):
        for baseline, m in per_split[split].items():
            grades = list(m["auc_by_severity"])
            ax.plot(range(len(grades)), [m["auc_by_severity"][g] for g in grades], marker="o", label=baseline)
            ax.set_xticks(range(len(grades)), grades)
        ax.axhline(0.5, color="0.7", lw=0.8, ls="--")
        ax.set(title=f"{task} / {split}", xlabel="severity grade of the positives", ylabel="AUC against all negatives",
               ylim=(0.3, 1.02))
        ax.legend(fontsize=7, loc="lower right")
    names.append(_save(fig, folder, f"severity_{_safe(task)}.png"))

    if all("auc_by_noise" in m for s in splits for m in per_split[s].values()):
        unit, _ = unit_of(snr_label)
        fig, axes = _panels(len(splits))
        for ax, split in zip(axes, splits):
            for baseline, m in per_split[split].items():
                bins = m["auc_by_noise"]
                ax.plot(range(len(bins)), [b["auc"] for b in bins], marker="o", label=baseline)
                ax.set_xticks(range(len(bins)), [f"{b['low']:.0f}–{b['high']:.0f}" for b in bins])
            ax.axhline(0.5, color="0.7", lw=0.8, ls="--")
            ax.set(title=f"{task} / {split}", xlabel=f"mean sensor noise density ({unit})" if unit else snr_label,
                   ylabel="AUC", ylim=(0.3, 1.02))
            ax.legend(fontsize=7, loc="lower right")
        names.append(_save(fig, folder, f"noise_{_safe(task)}.png"))
    return names


def confusion_figure(folder: Path, task: str, per_baseline: dict) -> str:
    """One panel per baseline: counts, coloured by the share of the true class."""
    fig, axes = _panels(len(per_baseline))
    for ax, (baseline, m) in zip(axes, per_baseline.items()):
        c = np.array(m["confusion"], float)
        share = c / np.maximum(c.sum(axis=1, keepdims=True), 1)
        ax.imshow(share, vmin=0, vmax=1, cmap="Blues")
        labels = [x.replace("_", " ") for x in m["classes"]]
        ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=7)
        ax.set_yticks(range(len(labels)), labels, fontsize=7)
        for i in range(len(labels)):
            for j in range(len(labels)):
                ax.text(j, i, int(c[i, j]), ha="center", va="center", fontsize=8,
                        color="white" if share[i, j] > 0.6 else "black")
        ax.set(title=f"{baseline} (bal. acc. {m['balanced_accuracy']['value']:.2f})", xlabel="predicted",
               ylabel="true")
    fig.suptitle(task, fontsize=9)
    return _save(fig, folder, f"confusion_{_safe(task)}.png")


def regression_figure(folder: Path, task: str, label: str, per_baseline: dict) -> str:
    unit, scale = unit_of(label)
    fig, axes = _panels(len(per_baseline))
    for ax, (baseline, m) in zip(axes, per_baseline.items()):
        t, p = np.array(m["truth"]) * scale, np.array(m["predicted"]) * scale
        ax.scatter(t, p, s=8, alpha=0.6)
        top = max(t.max(), p.max()) * 1.05
        ax.plot([0, top], [0, top], color="0.6", lw=0.8, ls="--")
        ax.set(title=f"{baseline} (MAE {m['mae']['value'] * scale:.2f} {unit})", xlabel=f"true {plain(label)} ({unit})",
               ylabel=f"predicted {plain(label)} ({unit})", xlim=(0, top), ylim=(min(0, p.min() * 1.05), top))
    fig.suptitle(task, fontsize=9)
    return _save(fig, folder, f"regression_{_safe(task)}.png")
