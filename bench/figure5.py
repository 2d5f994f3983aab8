"""Fig. 5 from the simulated teacher: effort, discomfort and their weighted sum per arm.

The right hand draws an "8" the whole time; the left arm is held still at a comfortable posture
(I), then at three tiring or awkward postures (II-IV). Markers come from the human model
(ts_sim.mocap_teacher, 2 mm noise), are mapped back by the marker IK and evaluated per arm.

    .venv/bin/python bench/figure5.py [--out docs/figures/figure5.png]

Prints per phase and arm the mean costs and whether the left arm's phase I separates from II-IV.
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt
import numpy as np

from ts_human_model.pipeline import HumanModelPipeline, collect
from ts_sim.mocap_teacher import Figure8Config, figure8_demonstration


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', default='docs/figures/figure5.png')
    parser.add_argument('--noise', type=float, default=0.002, help='marker noise (m)')
    args = parser.parse_args()
    demo = figure8_demonstration(Figure8Config(noise_m=args.noise), np.random.default_rng(5))
    pipeline = HumanModelPipeline()
    seq = collect([pipeline.process(t, demo.labels, demo.positions[k])
                   for k, t in enumerate(demo.times)])
    st = pipeline.costs.settings
    phase = np.array(demo.phase)
    print(f'IK residual RMS: median {np.median(seq.residual_rms) * 1e3:.2f} mm, '
          f'max {np.max(seq.residual_rms) * 1e3:.2f} mm over {len(demo.times)} frames')
    print('phase arm    effort[N^2m^2] discomfort combined static important')
    for name in ('I', 'II', 'III', 'IV'):
        m = phase == name
        for side in ('right', 'left'):
            print(f'{name:5s} {side:6s} {seq.effort[side][m].mean():13.1f} '
                  f'{seq.discomfort[side][m].mean():10.2f} {seq.combined[side][m].mean():8.3f} '
                  f'{seq.static[side][m].mean():6.2f} {seq.important[side][m].mean():9.2f}')
    left = seq.combined['left']
    still = seq.static['left']
    i_max = left[(phase == 'I') & still].max()
    rest_min = min(left[(phase == p) & still].min() for p in ('II', 'III', 'IV'))
    print(f'left arm, still frames: phase I max combined {i_max:.3f} < threshold '
          f'{st.important_threshold} < phases II-IV min {rest_min:.3f}: '
          f'{"separated" if i_max < st.important_threshold < rest_min else "NOT separated"}')

    t = seq.times
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    effort_th = st.important_threshold * pipeline.costs.effort_scale / st.effort_weight
    disc_th = st.important_threshold * pipeline.costs.discomfort_scale / st.discomfort_weight
    rows = [('effort', seq.effort, 'effort $C_{effort}$ [N$^2$m$^2$]', effort_th),
            ('discomfort', seq.discomfort, 'discomfort $C_{discomfort}$', disc_th),
            ('combined', seq.combined, 'weighted sum', st.important_threshold)]
    for ax, (_key, values, label, threshold) in zip(axes, rows, strict=True):
        ax.plot(t, values['right'], 'b-', label='right hand (draws the 8)')
        ax.plot(t, values['left'], 'r--', label='left hand (held still)')
        ax.axhline(threshold, color='k', ls=':', lw=1, label='threshold')
        ax.set_ylabel(label)
        for name in ('I', 'II', 'III', 'IV'):
            idx = np.flatnonzero(phase == name)
            ax.axvspan(t[idx[0]], t[idx[-1]], color='0.92', zorder=0)
            if ax is axes[0]:
                ax.text(t[idx].mean(), 0.95, name, transform=ax.get_xaxis_transform(),
                        ha='center', va='top')
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc='lower center', ncol=3, fontsize=9)
    axes[-1].set_xlabel('time [s]')
    fig.suptitle('Fig. 5 reproduced: simulated teacher, 49-DOF model, marker IK')
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(args.out, dpi=110)
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
