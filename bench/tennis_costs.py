"""The human model on the real tennis-serve recording: IK residuals and per-arm costs.

    .venv/bin/python bench/tennis_costs.py [--out docs/figures/tennis_costs.png]

Data: kinematics_tennis_serve.c3d (kineticstoolkit, Apache-2.0; OptiTrack, 50 Hz, 39 Plug-in-Gait
style markers, five serves). The default Plug-in-Gait upper-body map is used as is and after a
subject calibration of the marker offsets on the first 2 s (standing still before the first
serve). Prints the residuals per marker and per-serve costs, writes the plot.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt
import numpy as np

from ts_human_model.mocap_io import read_c3d
from ts_human_model.pipeline import HumanModelPipeline

DATA = Path(__file__).resolve().parents[1] / 'src/ts_human_model/test/data'
SERVES_S = (3.5, 7.0, 10.5, 14.0, 18.0)  # approximate serve times (data README)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--file', default=str(DATA / 'kinematics_tennis_serve.c3d'))
    parser.add_argument('--out', default='docs/figures/tennis_costs.png')
    parser.add_argument('--calibration-s', type=float, default=2.0)
    args = parser.parse_args()
    rec = read_c3d(args.file)
    print(f'{Path(args.file).name}: {rec.n_frames} frames at {rec.rate_hz:g} Hz, '
          f'{len(rec.labels)} markers ({rec.source_unit})')
    raw = HumanModelPipeline()
    seq_raw = raw.process_recording(rec)
    pipeline = HumanModelPipeline()
    n_cal = int(args.calibration_s * rec.rate_hz)
    frames = np.array([pipeline.targets(rec.labels, rec.positions[k]) for k in range(n_cal)])
    moved = pipeline.ik.calibrate(frames)
    seq = pipeline.process_recording(rec)
    per_marker = []
    for k in range(rec.n_frames):  # per-marker residuals of the calibrated run
        pipeline.ik.q = seq.q[k]
        targets = pipeline.targets(rec.labels, rec.positions[k])
        per_marker.append(np.linalg.norm(pipeline.ik.marker_positions(seq.q[k]) - targets, axis=1))
    per_marker = np.array(per_marker)
    for name, s in (('map offsets', seq_raw), ('calibrated offsets', seq)):
        r = s.residual_rms * 1e3
        print(f'IK residual RMS per frame ({name}): median {np.nanmedian(r):.1f} mm, '
              f'95th percentile {np.nanpercentile(r, 95):.1f} mm, max {np.nanmax(r):.1f} mm; '
              f'held frames {int(s.held.sum())}')
    print(f'calibration moved the marker offsets by {np.median(moved) * 1e3:.0f} mm (median)')
    print('marker  median residual [mm] (calibrated)')
    for label, v in zip(pipeline.marker_map.labels, np.nanmedian(per_marker, axis=0), strict=True):
        print(f'  {label:5s} {v * 1e3:6.1f}')
    t = seq.times
    for side in ('right', 'left'):
        peaks = []
        for ts in SERVES_S:
            m = (t > ts - 1.0) & (t < ts + 1.0)
            peaks.append(f'{seq.effort[side][m].max():.0f}/{seq.discomfort[side][m].max():.2f}')
        print(f'{side} arm: max effort/discomfort around each serve: {", ".join(peaks)}; '
              f'median over the recording {np.median(seq.effort[side]):.0f}/'
              f'{np.median(seq.discomfort[side]):.2f}')

    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    for ax, key, label in ((axes[0], 'effort', 'effort [N$^2$m$^2$]'),
                           (axes[1], 'discomfort', 'discomfort'),
                           (axes[2], 'combined', 'weighted sum')):
        values = getattr(seq, key)
        ax.plot(t, values['right'], 'b-', lw=1, label='right arm')
        ax.plot(t, values['left'], 'r--', lw=1, label='left arm')
        ax.set_ylabel(label)
    axes[2].axhline(pipeline.costs.settings.important_threshold, color='k', ls=':', lw=1,
                    label='threshold')
    axes[3].plot(t, seq_raw.residual_rms * 1e3, color='0.6', lw=1, label='map offsets')
    axes[3].plot(t, seq.residual_rms * 1e3, 'k-', lw=1, label='calibrated offsets')
    axes[3].set_ylabel('IK residual RMS [mm]')
    axes[3].set_xlabel('time [s]')
    for ax in axes:
        for ts in SERVES_S:
            ax.axvline(ts, color='g', lw=0.6, alpha=0.5)
        ax.legend(loc='upper right', fontsize=8)
    fig.suptitle('Tennis serves (real OptiTrack data): 49-DOF model, per-arm costs')
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
