"""Pytest plugin that runs ROS 2 node processes for cross-process tests.

Registered for the whole workspace by ``-p ts_bringup.node_harness`` in ``pyproject.toml``.
Each test that asks for ``ros_graph`` gets a private ``ROS_DOMAIN_ID``, DDS on loopback, the
workspace Fast DDS profile and a log folder; every process it starts runs in its own process group
and is ended on teardown, also when the test fails. Logs of a failed test are printed.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pytest

WORKSPACE = Path(__file__).resolve().parents[3]
FASTDDS_PROFILE = Path(__file__).resolve().parents[1] / 'config' / 'fastdds.xml'

# Domain ids 1..101 are valid; spread workers of one run (and several runs) across them.
_domain_counter = itertools.count((os.getpid() * 7) % 90)


def next_domain_id() -> int:
    """A domain id for one test, different from the previous ones of this process."""
    return 1 + (next(_domain_counter) % 100)


def ros_environment(domain_id: int, log_dir: Path) -> dict[str, str]:
    """The environment a node process of a test runs with."""
    env = dict(os.environ)
    env.update(
        ROS_DOMAIN_ID=str(domain_id),
        ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
        FASTRTPS_DEFAULT_PROFILES_FILE=str(FASTDDS_PROFILE),
        RMW_IMPLEMENTATION='rmw_fastrtps_cpp',
        ROS_LOG_DIR=str(log_dir / 'ros'),
        PYTHONUNBUFFERED='1',
    )
    env.pop('ROS_LOCALHOST_ONLY', None)
    return env


def resolve_executable(exe: str) -> list[str]:
    """Command line prefix for a workspace executable name, a path, or ``-m module``."""
    if exe.startswith('-m '):
        return [sys.executable, '-m', exe[3:]]
    if os.sep in exe:
        return [exe]
    venv_bin = Path(sys.executable).parent / exe
    if venv_bin.exists():
        return [str(venv_bin)]
    for candidate in (WORKSPACE / 'install').glob(f'*/lib/*/{exe}'):
        return [str(candidate)]
    return [exe]


@dataclass
class NodeProcess:
    """One started process and where its output goes."""

    name: str
    popen: subprocess.Popen[bytes]
    log_path: Path

    def log(self) -> str:
        return self.log_path.read_text(errors='replace') if self.log_path.exists() else ''

    def alive(self) -> bool:
        return self.popen.poll() is None


@dataclass
class RosGraph:
    """Processes of one test, sharing a private domain."""

    log_dir: Path
    domain_id: int = field(default_factory=next_domain_id)
    processes: dict[str, NodeProcess] = field(default_factory=dict)

    @property
    def env(self) -> dict[str, str]:
        return ros_environment(self.domain_id, self.log_dir)

    def start(self, name: str, exe: str, *args: str, cwd: Path | None = None,
              extra_env: dict[str, str] | None = None) -> NodeProcess:
        """Start ``exe args`` in its own process group, output to ``<log_dir>/<name>.log``."""
        log_path = self.log_dir / f'{name}.log'
        log_file = log_path.open('wb')
        popen = subprocess.Popen(
            [*resolve_executable(exe), *args],
            stdout=log_file,
            stderr=subprocess.STDOUT,
            env={**self.env, **(extra_env or {})},
            cwd=cwd,
            start_new_session=True,
        )
        log_file.close()
        process = NodeProcess(name, popen, log_path)
        self.processes[name] = process
        return process

    def run(
        self, exe: str, *args: str, timeout: float = 60.0, check: bool = False
    ) -> subprocess.CompletedProcess[str]:
        """Run a command to completion in this graph's environment."""
        result = subprocess.run(
            [*resolve_executable(exe), *args],
            capture_output=True,
            text=True,
            env=self.env,
            timeout=timeout,
            check=False,
        )
        if check and result.returncode != 0:
            raise AssertionError(
                f'{exe} exited {result.returncode}:\n{result.stdout}\n{result.stderr}'
            )
        return result

    def wait_log(self, name: str, pattern: str, timeout: float = 15.0) -> None:
        """Wait until process ``name`` printed ``pattern``; fail if it exits or time runs out."""
        process = self.processes[name]
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if pattern in process.log():
                return
            if not process.alive():
                raise AssertionError(
                    f'{name} exited ({process.popen.returncode}) before printing '
                    f'{pattern!r}:\n{process.log()}'
                )
            time.sleep(0.05)
        raise AssertionError(f'{name} did not print {pattern!r} in {timeout} s:\n{process.log()}')

    def wait_exit(self, name: str, timeout: float = 30.0) -> int:
        """Wait for process ``name`` to end by itself and return its exit code."""
        return self.processes[name].popen.wait(timeout=timeout)

    def signal(self, name: str, sig: int = signal.SIGTERM) -> None:
        """Send ``sig`` to the process group of ``name``."""
        process = self.processes[name]
        if process.alive():
            os.killpg(process.popen.pid, sig)

    def stop(self, name: str, timeout: float = 5.0) -> int | None:
        """SIGINT the process group, then SIGKILL after ``timeout``."""
        process = self.processes[name]
        if process.alive():
            os.killpg(process.popen.pid, signal.SIGINT)
            try:
                process.popen.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(process.popen.pid, signal.SIGKILL)
                process.popen.wait(timeout=timeout)
        return process.popen.returncode

    def stop_all(self) -> None:
        for name in list(self.processes):
            with contextlib.suppress(ProcessLookupError):
                self.stop(name)

    def logs(self) -> str:
        return '\n'.join(f'----- {p.name} -----\n{p.log()}' for p in self.processes.values())


@pytest.hookimpl(tryfirst=True, hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]) -> Iterator[None]:
    outcome = yield
    report = outcome.get_result()
    setattr(item, f'rep_{report.when}', report)


@pytest.fixture
def ros_graph(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[RosGraph]:
    """A private ROS graph for one test; every process is ended on teardown."""
    graph = RosGraph(log_dir=tmp_path)
    try:
        yield graph
    finally:
        graph.stop_all()
        report = getattr(request.node, 'rep_call', None)
        if report is not None and report.failed:
            sys.stderr.write(graph.logs())


@pytest.fixture
def ros_env(tmp_path: Path) -> dict[str, str]:
    """Environment for an in-process rclpy context of a test (private domain, loopback)."""
    return ros_environment(next_domain_id(), tmp_path)


def in_process_ros(env: dict[str, str]) -> Sequence[str]:
    """Apply ``env``'s ROS variables to this process (for in-process rclpy use in a test)."""
    keys = ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'FASTRTPS_DEFAULT_PROFILES_FILE',
            'RMW_IMPLEMENTATION', 'ROS_LOG_DIR')
    for key in keys:
        os.environ[key] = env[key]
    return keys


def latched_messages(env: dict[str, str], topics: dict[str, tuple[str, type]],
                     timeout: float = 20.0) -> dict[str, object]:
    """The latest latched message of each ``name: (topic, message class)``, as a late joiner
    gets them (reliable, transient local), from an in-process rclpy context of its own."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    in_process_ros(env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('latched_probe', context=ctx)
    got: dict[str, object] = {}
    for name, (topic, cls) in topics.items():
        node.create_subscription(cls, topic, lambda m, name=name: got.__setitem__(name, m),
                                 latched)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline and len(got) < len(topics):
            executor.spin_once(timeout_sec=0.1)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    missing = sorted(set(topics) - set(got))
    assert not missing, f'no latched message on {[topics[m][0] for m in missing]}'
    return got
