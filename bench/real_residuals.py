"""IK residuals of the human model on the real C3D recordings (map offsets and calibrated).

    .venv/bin/python bench/real_residuals.py

Tennis serves with the Plug-in-Gait upper-body map (calibration on the first 2 s), pyomeca's
seated pick-and-place with the pyomeca_right_arm map (calibration on the first 1 s); default
1.8 m, 81.4 kg model. Prints median, 95th percentile and maximum of the per-frame RMS residual.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ts_human_model.mocap_io import read_c3d
from ts_human_model.pipeline import HumanModelPipeline

DATA = Path(__file__).resolve().parents[1] / 'src/ts_human_model/test/data'
CASES = (('kinematics_tennis_serve.c3d', 'plug_in_gait_upper_body', 2.0),
         ('markers_analogs.c3d', 'pyomeca_right_arm', 1.0))


def main() -> int:
    for file, map_name, cal_s in CASES:
        rec = read_c3d(DATA / file)
        pipeline = HumanModelPipeline(marker_map=map_name)
        used = sum(i is not None for i in pipeline.marker_map.resolve(rec.labels))
        for calibrated in (False, True):
            if calibrated:
                n = int(cal_s * rec.rate_hz)
                pipeline.ik.calibrate(np.array([pipeline.targets(rec.labels, rec.positions[k])
                                                for k in range(n)]))
            seq = pipeline.process_recording(rec)
            r = seq.residual_rms * 1e3
            what = f'calibrated on the first {cal_s:g} s' if calibrated else 'map offsets'
            print(f'{file} ({map_name}, {used} of {len(rec.labels)} markers, {what}): median '
                  f'{np.nanmedian(r):.1f} mm, p95 {np.nanpercentile(r, 95):.1f} mm, max '
                  f'{np.nanmax(r):.1f} mm, held frames {int(seq.held.sum())} of {rec.n_frames}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
