"""Fig. 3-style comparison of the demonstrations per task space (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ts_pool.pool import TaskSpacePool

from .selection import SelectionResult

AXIS_COLOURS = ('tab:red', 'tab:green', 'tab:blue')


def plot_comparison(pool: TaskSpacePool, result: SelectionResult, path: str | Path,
                    max_spaces: int = 12) -> Path:
    """One panel per task space (ranked, aliases left out): every demonstration's dimensions
    over normalised time, title with the combined score; selected panels framed in dark red."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    rows = [s for s in result.spaces if not pool.space(s.name).alias_of][:max_spaces]
    n = len(rows)
    cols = min(4, n)
    lines = int(np.ceil(n / cols))
    fig, axes = plt.subplots(lines, cols, figsize=(3.6 * cols, 2.8 * lines), squeeze=False)
    for ax in axes.flat[n:]:
        ax.axis('off')
    for ax, s in zip(axes.flat, rows, strict=False):
        space = pool.space(s.name)
        for traj in pool.trajectories(s.name):
            u = np.linspace(0.0, 1.0, len(traj))
            for k in range(traj.shape[1]):
                ax.plot(u, traj[:, k], color=AXIS_COLOURS[k % 3], alpha=0.7, lw=1.0)
        ax.set_title(f'{s.name}\nscore {s.score:.2f}', fontsize=9,
                     color='darkred' if s.selected else 'black')
        ax.set_xlabel('normalised time', fontsize=8)
        ax.set_ylabel(space.unit, fontsize=8)
        ax.tick_params(labelsize=7)
        if s.selected:
            for spine in ax.spines.values():
                spine.set_edgecolor('darkred')
                spine.set_linewidth(2.0)
    fig.suptitle('Demonstrations per task space (axes x/rx red, y/ry green, z blue)', fontsize=10)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out
