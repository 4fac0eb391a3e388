"""Figures of a simulated operator study, like the seed paper's Fig. 11(d): the
per-participant means of peak swing, collisions and completion time, unshaped against
shaped."""

from __future__ import annotations

from typing import Any

from matplotlib.figure import Figure

__all__ = ["study_figure"]

_PANELS = (("peak_swing_deg", "peak swing (deg)"), ("collisions", "collisions per trial"),
           ("completion_time_s", "completion time (s)"))
_COLORS = {"unshaped": "#c0392b", "shaped": "#2471a3"}


def study_figure(study: dict[str, Any], title: str = "") -> Figure:
    """Three panels of per-participant means (bars: unshaped and shaped side by side, the
    study mean as a dashed line per mode).

    Parameters
    ----------
    study : dict
        :meth:`crane_advisor.trials.study.Study.to_dict`.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    people = study["participant_means"]
    fig = Figure(figsize=(11, 3.8))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 3)
    labels = [f"P{e['participant']}" for e in people]
    x = list(range(len(people)))
    for ax, (key, label) in zip(axes, _PANELS, strict=True):
        for k, mode in enumerate(("unshaped", "shaped")):
            values = [e[mode][key] for e in people]
            shown = [0.0 if v is None else v for v in values]
            ax.bar([i + (k - 0.5) * 0.38 for i in x], shown, width=0.38, color=_COLORS[mode], label=mode)
            known = [v for v in values if v is not None]
            if known:
                ax.axhline(sum(known) / len(known), color=_COLORS[mode], linestyle="--", linewidth=1)
        test = study["tests"][{"peak_swing_deg": "peak_swing", "collisions": "collisions",
                               "completion_time_s": "completion_time"}[key]]
        p = test.get("p_value")
        ax.set_title(f"{label}\nWilcoxon p = {p:.3g}" if p is not None else label, fontsize=10)
        ax.set_xticks(x, labels)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
