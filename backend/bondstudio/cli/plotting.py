"""PNG plots of a result (for the CLI): the model's own plots, stacked on a shared time axis."""

from __future__ import annotations

from pathlib import Path

from bondstudio.model.document import ModelDocument
from bondstudio.solving.simulate import Result


def plot_result(doc: ModelDocument, result: Result, path: str | Path) -> None:
    """Draw the document's plots (or its states when it names none) to a PNG file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [(p.title + (f" ({p.figure})" if p.figure else ""), p.signals) for p in doc.plots]
    if not panels:
        names = [c for c in result.columns if "." not in c or c.endswith((".p", ".q"))][:6]
        panels = [("States and outputs", names)]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8, 2.6 * len(panels)), squeeze=False)
    units = {name: out.unit for name, out in doc.outputs.items()}
    units.update({o.name: o.unit for o in doc.observers})
    for ax, (title, signals) in zip(axes[:, 0], panels):
        for name in signals:
            if name in result.series:
                label = f"{name} [{units[name]}]" if units.get(name) else name
                ax.plot(result.t, result.series[name], label=label, linewidth=1.6)
        ax.set_title(title, fontsize=11)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=9, loc="best")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(doc.name, fontsize=12)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
