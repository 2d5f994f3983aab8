"""``report``: the experiment report of one run, from its results bag.

Reads what the node graph published (``<results>/bag``), rebuilds the task space pool from the
pool's own messages, and writes into the results folder:

- ``report.md`` with the paper's figures regenerated from the run (``figures/*.png``): Fig. 2
  (demonstrations in world coordinates and relative to the salient object), Fig. 3 (comparison
  of the demonstrations per task space), the Task Blending Matrix over time, Fig. 5 when the bag
  has mocap markers (effort, discomfort, combined cost, threshold), and the reproduced movement
  in new scenes;
- ``summary.json``: ``selected``, ``scores``, ``reproduction`` (endpoint errors), ``wall_s``,
  ``status`` and ``problems``.

The live selection is also checked against the selector's core run on the recorded pool.
Every step that cannot be done is said in the report instead of failing the run.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .cli_args import OneLineArgumentParser

OUTPUT_TOPICS = (
    '/task_space_pool/demonstrations', '/task_space_pool/description',
    '/task_space_selector/scores', '/task_space_selector/selection',
    '/task_space_selector/blending', '/human_model/costs', '/reproduction/task_path',
    '/reproduction/joint_trajectory', '/attention/salient_object', '/tracker/objects',
    '/demonstration/boundary',
)


@dataclass
class RunRecord:
    """The messages of a results bag that the report needs (last one per latched topic)."""

    trajectories: dict[int, Any] = field(default_factory=dict)
    description: Any = None
    scores: Any = None
    selection: Any = None
    blending: Any = None
    costs: list[tuple[float, Any]] = field(default_factory=list)
    task_path: Any = None
    joint_trajectory: Any = None
    salient: list[str] = field(default_factory=list)
    boundaries: list[tuple[float, int]] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)


def read_run(bag_path: Path) -> RunRecord:
    """Collect the results bag's messages (streamed; only the last latched state is kept)."""
    from ts_pool.conversions import boundary_from_message, trajectory_index
    from ts_rosbag import open_bag

    run = RunRecord()
    with open_bag(bag_path) as bag:
        topics = [t for t in OUTPUT_TOPICS if t in bag.topics]
        run.counts = {t: bag.topics[t].count for t in bag.topics}
        for topic, t_ns, msg in bag.messages(topics):
            if topic == '/task_space_pool/demonstrations':
                run.trajectories[trajectory_index(msg)] = msg
            elif topic == '/task_space_pool/description':
                run.description = msg
            elif topic == '/task_space_selector/scores':
                run.scores = msg
            elif topic == '/task_space_selector/selection':
                run.selection = msg
            elif topic == '/task_space_selector/blending':
                run.blending = msg
            elif topic == '/human_model/costs':
                run.costs.append((t_ns / 1e9, msg))
            elif topic == '/reproduction/task_path':
                run.task_path = msg
            elif topic == '/reproduction/joint_trajectory':
                run.joint_trajectory = msg
            elif topic == '/attention/salient_object' and msg.data:
                run.salient.append(msg.data)
            elif topic == '/demonstration/boundary':
                run.boundaries.append(boundary_from_message(msg))
    return run


def cost_traces(run: RunRecord, demonstrations: list[int]) -> dict[int, Any]:
    """The arm cost traces of the recorded ``/human_model/costs``, cut by the recorded
    boundaries as the selector node cuts them; all of ``demonstrations`` or none (the node
    leaves the kinetic criterion out unless every demonstration has a trace)."""
    from ts_human_model.conversions import costs_to_trace, diagnostics_to_costs
    from ts_pool.demonstration import BoundaryCutter

    if not run.costs or not run.boundaries:
        return {}
    cutter: BoundaryCutter = BoundaryCutter()
    for stamp, index in run.boundaries:
        cutter.boundary(stamp, index)
    for _, msg in run.costs:
        t, costs = diagnostics_to_costs(msg)
        cutter.add(t, costs, 'costs')
    traces = {}
    for segment in cutter.finish():
        traces[segment.index] = costs_to_trace([(t, c) for t, _source, c in segment.items])
    if not all(k in traces for k in demonstrations):
        return {}
    return {k: traces[k] for k in demonstrations}


class Report:
    """Markdown sections, figures and summary fields, built step by step."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.figures = folder / 'figures'
        self.figures.mkdir(parents=True, exist_ok=True)
        self.lines: list[str] = []
        self.summary: dict[str, Any] = {'problems': []}

    def problem(self, text: str) -> None:
        self.summary['problems'].append(text)

    def step(self, what: str, fn: Callable[[], None]) -> None:
        """Run one part of the report; a failure becomes a line in the report, not a crash."""
        try:
            fn()
        except Exception as err:  # the report must be written whatever one part does
            detail = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
            self.problem(f'{what}: {detail}')
            self.lines += [f'*{what} could not be done: {detail}*', '']
            sys.stderr.write(f'report: {what}: {detail}\n')
            if '--debug' in sys.argv:
                traceback.print_exc()

    def figure(self, fig: Any, name: str, caption: str) -> None:
        path = self.figures / name
        fig.savefig(path, dpi=90, bbox_inches='tight')
        import matplotlib.pyplot as plt

        plt.close(fig)
        self.lines += [f'![{caption}](figures/{name})', '', f'*{caption}*', '']


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    return plt


def fig2_demonstrations(report: Report, pool: Any) -> None:
    """Paper Fig. 2: each demonstration in world coordinates and relative to the salient object."""
    plt = _pyplot()
    names = {s.name for s in pool.task_spaces}
    world = [f'A.1[{o}]' for o in pool.objects if f'A.1[{o}]' in names]
    relative = 'A.5[salient,other]' if 'A.5[salient,other]' in names else None
    rows = [('world', world)] + ([('relative to the salient object', [relative])]
                                 if relative else [])
    fig, axes = plt.subplots(len(rows), 3, figsize=(12, 3.4 * len(rows)), squeeze=False,
                             constrained_layout=True)
    colours = plt.cm.tab10(np.arange(len(pool.demonstrations)) % 10)
    for r, (label, spaces) in enumerate(rows):
        for a, axis in enumerate('xyz'):
            ax = axes[r, a]
            for d, demo in enumerate(pool.demonstrations):
                t = np.linspace(0.0, 1.0, demo.values.shape[0])
                for k, space in enumerate(spaces):
                    ax.plot(t, demo.values[:, pool.columns(space)][:, a], color=colours[d],
                            ls=['-', '--', ':', '-.'][k % 4], lw=1.2,
                            label=f'demo {demo.index} {space}' if a == 0 else None)
            ax.set_title(f'{label}: {axis}')
            ax.set_xlabel('normalised time')
            ax.set_ylabel('m')
            ax.grid(alpha=0.3)
        if r == 0:
            axes[r, 0].legend(fontsize=6, loc='best')
    report.figure(fig, 'fig2_demonstrations.png',
                  'Fig. 2: demonstrations in world coordinates (top) and relative to the salient '
                  'object (bottom); one colour per demonstration')


def blending_figure(report: Report, result: Any) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(10, 3.2))
    for j, name in enumerate(result.dimension_names):
        ax.plot(result.times, result.blending[:, j], label=name)
    ax.set_xlabel('time on the reference demonstration (s)')
    ax.set_ylabel('B_t (diagonal)')
    ax.set_title(f'Task Blending Matrix ({result.blending_rule})')
    ax.legend(fontsize=7, ncol=3)
    ax.grid(alpha=0.3)
    report.figure(fig, 'blending.png', 'Diagonal of the Task Blending Matrix B_t over time '
                  '(eq. 7/8) for the selected dimensions')


def fig5_costs(report: Report, costs: list[tuple[float, Any]]) -> None:
    """Paper Fig. 5: effort, discomfort and combined cost per arm over time, with the threshold."""
    from ts_human_model.conversions import diagnostics_to_costs
    from ts_human_model.costs import CostSettings

    plt = _pyplot()
    rows: dict[str, list[tuple[float, float, float, float]]] = {}
    for _, msg in costs:
        t, arms = diagnostics_to_costs(msg)
        for side, c in arms.items():
            rows.setdefault(side, []).append((t, c.effort, c.discomfort, c.combined))
    if not rows:
        raise ValueError('no arm costs in /human_model/costs')
    threshold = CostSettings().important_threshold
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    styles = {'right': ('tab:blue', '-'), 'left': ('tab:red', '--')}
    t0 = min(r[0][0] for r in rows.values())
    for side, values in rows.items():
        v = np.asarray(values)
        colour, ls = styles.get(side, ('k', ':'))
        for k, label in enumerate(('effort (N^2 m^2)', 'discomfort', 'combined')):
            axes[k].plot(v[:, 0] - t0, v[:, k + 1], color=colour, ls=ls, label=f'{side} arm')
            axes[k].set_ylabel(label)
            axes[k].grid(alpha=0.3)
    axes[2].axhline(threshold, color='k', ls=':', lw=1, label='importance threshold')
    axes[0].legend()
    axes[2].legend()
    axes[2].set_xlabel('time (s)')
    report.figure(fig, 'fig5_costs.png', 'Fig. 5: effort, discomfort and their weighted sum per '
                  'arm (right: solid blue, left: dashed red) with the importance threshold')


def reproduction_figure(report: Report, paths: list[tuple[Any, list[Any]]]) -> None:
    """``paths``: per scene the robot's hand path (T, H, 3) and the target paths (T, 3)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    for i, (y, targets) in enumerate(paths):
        colour = plt.cm.tab10(i)
        for ax, (a, b) in zip(axes, ((0, 1), (1, 2)), strict=True):
            for h in range(y.shape[1]):
                ax.plot(y[:, h, a], y[:, h, b], lw=1.2, color=colour,
                        label=f'scene {i}' if h == 0 else None)
            for target in targets:
                ax.plot(target[:, a], target[:, b], ls=':', color=colour)
                ax.plot(target[-1, a], target[-1, b], 'x', color=colour, ms=8)
    for ax, (xl, yl, title) in zip(axes, (('x', 'y', 'top view'), ('y', 'z', 'side view')),
                                   strict=True):
        ax.set_xlabel(f'world {xl} (m)')
        ax.set_ylabel(f'world {yl} (m)')
        ax.set_title(title)
        ax.set_aspect('equal', adjustable='datalim')
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    report.figure(fig, 'reproduction.png', 'Reproduced hand paths of the robot (solid) and the '
                  'targets from the learned relation (dotted, end marked x) in new scenes')


def _reproduction_study(pool: Any, result: Any, placements: int, conn: Any) -> None:
    """Worker process: the reproduction study, sent back as JSON plus the paths to draw."""
    try:
        from ts_reproduction.offline import reproduce_study

        study = reproduce_study(pool, result, n_placements=placements, seed=0)
        paths = [(rep.result.rollout.y, [t.target for t in rep.targets.values()])
                 for rep in study.reproductions[:4]]
        conn.send((study.to_json(), paths, None))
    except Exception as err:  # reported by the parent as a step that could not be done
        conn.send((None, None, f'{type(err).__name__}: {err}'))
    finally:
        conn.close()


def start_reproduction_study(pool: Any, result: Any, placements: int) -> Callable[[], Any]:
    """Run the study in a forked process (it and the figures each take one core); the returned
    function waits for it and gives ``(json, paths)``."""
    import multiprocessing

    ctx = multiprocessing.get_context('fork')
    parent, child = ctx.Pipe(duplex=False)
    worker = ctx.Process(target=_reproduction_study, args=(pool, result, placements, child),
                         daemon=True)
    worker.start()
    child.close()

    def wait() -> Any:
        try:
            data, paths, error = parent.recv()
        except EOFError:
            data, paths, error = None, None, 'the reproduction process died'
        worker.join(timeout=10)
        if error:
            raise RuntimeError(error)
        return data, paths

    return wait


def _scores_table(result: Any) -> list[str]:
    criteria = list(result.criteria)
    head = ['rank', 'task space', 'kind', 'objects', *criteria, 'score', 'selected',
            'conflict group']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for s in sorted(result.spaces, key=lambda s: s.rank):
        cells = [str(s.rank), f'`{s.name}`', s.kind, ', '.join(s.objects),
                 *(f'{s.scores.get(c, float("nan")):.3f}' for c in criteria), f'{s.score:.3f}',
                 '**yes**' if s.selected else 'no', s.conflict_group]
        lines.append('| ' + ' | '.join(cells) + ' |')
    return lines


def build_report(results: Path, bag: Path, wall_start: float | None, problems: list[str],
                 placements: int) -> dict[str, Any]:
    report = Report(results)
    report.lines += [f'# Task-space selection: {bag.name}', '',
                     f'- input bag: `{bag}`', f'- results bag: `{results / "bag"}`',
                     f'- written: {time.strftime("%Y-%m-%d %H:%M:%S %Z")}', '']
    for p in problems:
        report.problem(p)
    summary = report.summary
    summary.update(bag=str(bag), selected=[], scores={})
    state: dict[str, Any] = {}

    def load() -> None:
        if not (results / 'bag').exists():
            raise FileNotFoundError('the run recorded no results bag')
        state['run'] = run = read_run(results / 'bag')
        if run.description is None or not run.trajectories:
            raise ValueError('the pool published no demonstrations (was anything tracked?)')

    report.step('reading the results bag', load)
    run: RunRecord | None = state.get('run')

    def live_selection() -> None:
        from ts_selector.conversions import scores_from_message, selection_from_message

        if run is None or run.selection is None or run.scores is None:
            raise ValueError('the selector published no selection')
        summary['selected'] = selection_from_message(run.selection)
        summary['scores'] = scores_from_message(run.scores)

    if run is not None:
        report.step('reading the live selection', live_selection)

    def offline_check() -> None:
        from ts_pool.conversions import messages_to_pool
        from ts_selector.offline import default_criteria
        from ts_selector.selection import select

        assert run is not None
        pool = messages_to_pool(run.trajectories, run.description)
        # the kinetic criterion too when the run had a human model, as the live selector
        traces = cost_traces(run, [d.index for d in pool.demonstrations])
        result = select(pool, default_criteria(traces))
        state['pool'], state['result'] = pool, result
        report.lines += ['## Selection', '',
                         f'{len(pool.demonstrations)} demonstrations, {len(pool.task_spaces)} task '
                         f'spaces in the pool, objects {", ".join(pool.objects)}; selected: '
                         + ', '.join(f'`{s}`' for s in result.selected), '']
        report.lines += [*_scores_table(result), '']
        live = summary.get('scores') or {}
        diffs = []
        for s in result.spaces:
            if s.name in live and 'score' in live[s.name]:
                ref = float(live[s.name]['score'])
                diffs.append(abs(ref - s.score) / max(abs(s.score), 1e-12))
        same = summary['selected'] == list(result.selected)
        summary['offline_check'] = {'same_selection': same,
                                    'max_relative_score_difference':
                                        float(max(diffs)) if diffs else None}
        report.lines += [
            f'Live selector vs the selector core on the recorded pool: same selection: '
            f'**{same}**, largest relative score difference '
            f'{max(diffs) if diffs else float("nan"):.2e}.', '']
        if not summary['selected']:
            summary['selected'] = list(result.selected)

    if run is not None:
        report.step('recomputing the selection from the recorded pool', offline_check)
    pool, result = state.get('pool'), state.get('result')
    if pool is not None and result is not None and placements > 0:
        report.step('starting the reproduction study', lambda: state.update(
            study=start_reproduction_study(pool, result, placements)))
    if pool is not None and result is not None:
        report.lines += ['## Figures', '']
        report.step('Fig. 2', lambda: fig2_demonstrations(report, pool))

        def fig3() -> None:
            from ts_selector.plotting import plot_comparison

            plot_comparison(pool, result, report.figures / 'fig3_task_spaces.png')
            report.lines += ['![Fig. 3](figures/fig3_task_spaces.png)', '',
                             '*Fig. 3: the demonstrations in each task space of the pool, ranked '
                             'by score; selected task spaces framed in dark red*', '']

        report.step('Fig. 3', fig3)
        report.step('Task Blending Matrix figure', lambda: blending_figure(report, result))
    if run is not None and run.costs:
        report.step('Fig. 5', lambda: fig5_costs(report, run.costs))

    def reproduction() -> None:
        data, paths = state['study']()
        summary['reproduction'] = data
        e, b = data['endpoint_error_m'], data['baseline_endpoint_error_m']
        report.lines += [
            '## Reproduction in new scenes', '',
            f'Robot `{data["robot"]}`; learned in {", ".join(data["selected"])} '
            f'(GMM with {data["n_components"]} components); {data["placements"]} random new '
            'placements of the objects.', '',
            '| model | endpoint error median (mm) | p95 (mm) | max (mm) |', '|---|---|---|---|',
            f'| selected task spaces | {1e3 * e["median"]:.1f} | {1e3 * e["p95"]:.1f} '
            f'| {1e3 * e["max"]:.1f} |',
            f'| absolute positions (baseline: {", ".join(data["baseline_task_spaces"])}) '
            f'| {1e3 * b["median"]:.1f} | {1e3 * b["p95"]:.1f} | {1e3 * b["max"]:.1f} |', '',
            f'Joint-limit violations: {data["joint_limit_violations"]}.', '']
        reproduction_figure(report, paths)

    if 'study' in state:
        report.step('reproduction in new scenes', reproduction)
    if run is not None and run.joint_trajectory is not None:
        n = len(run.joint_trajectory.points)
        report.lines += [f'The live `reproduction` node published a {n}-point joint trajectory '
                         f'for {len(run.joint_trajectory.joint_names)} joints.', '']
    if run is not None:
        report.lines += ['## Messages recorded', '', '| topic | messages |', '|---|---|',
                         *(f'| `{t}` | {n} |' for t, n in sorted(run.counts.items())), '']
    summary['status'] = 'complete' if not summary['problems'] else 'incomplete'
    if summary['problems']:
        report.lines += ['## What could not be done', '',
                         *(f'- {p}' for p in summary['problems']), '']
    summary['wall_s'] = round(time.time() - wall_start, 3) if wall_start else None
    report.lines.insert(5, f'- wall time, command to report: {summary["wall_s"]} s')
    (results / 'report.md').write_text('\n'.join(report.lines) + '\n')
    tmp = results / 'summary.json.tmp'
    tmp.write_text(json.dumps(summary, indent=2, default=float) + '\n')
    tmp.replace(results / 'summary.json')
    return summary


def main(argv: list[str] | None = None) -> int:
    parser = OneLineArgumentParser(prog='report', description=__doc__.split('\n\n')[0],
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--results', required=True, type=Path, help='the run\'s results folder')
    parser.add_argument('--bag', required=True, type=Path, help='the input bag of the run')
    parser.add_argument('--wall-start', type=float, default=None,
                        help='epoch seconds when the run started (for wall_s)')
    parser.add_argument('--problem', action='append', default=[],
                        help='something the run could not do (repeatable)')
    parser.add_argument('--placements', type=int, default=20,
                        help='random new scenes for the reproduction study (0: skip)')
    parser.add_argument('--debug', action='store_true', help='print tracebacks of failed steps')
    parser.add_argument('--final-results', type=Path, default=None,
                        help='where the caller moves the results folder when the report is '
                             'written (the report path printed; default: --results)')
    args = parser.parse_args(argv)
    if not args.results.is_dir():
        parser.error(f'results folder {args.results} does not exist')
    summary = build_report(args.results, args.bag, args.wall_start, args.problem,
                           args.placements)
    scores = summary.get('scores') or {}
    selected = ', '.join(
        f'{name} ({float(scores.get(name, {}).get("score", float("nan"))):.2f})'
        for name in summary.get('selected', [])) or 'none'
    print(f'selected: {selected}')
    rep = summary.get('reproduction')
    if rep:
        e = rep['endpoint_error_m']
        print(f'reproduction endpoint error: median {1e3 * e["median"]:.1f} mm, max '
              f'{1e3 * e["max"]:.1f} mm over {rep["placements"]} new scenes '
              f'(absolute-position baseline median '
              f'{1e3 * rep["baseline_endpoint_error_m"]["median"]:.1f} mm)')
    for p in summary['problems']:
        print(f'not done: {p}')
    print(f'report: {(args.final_results or args.results) / "report.md"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
