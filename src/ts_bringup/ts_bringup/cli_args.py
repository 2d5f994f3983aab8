"""Argument parsing shared by the bringup command-line tools: one-line errors, exit code 2."""

from __future__ import annotations

import argparse
import sys


class OneLineArgumentParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> None:
        sys.stderr.write(f'{self.prog}: {message} (see {self.prog} --help)\n')
        raise SystemExit(2)


def strip_ros_args(argv: list[str]) -> list[str]:
    """The arguments before ``--ros-args`` (rclpy takes the rest)."""
    if '--ros-args' in argv:
        return argv[: argv.index('--ros-args')]
    return argv


def parse_remaps(pairs: list[str], prog: str) -> dict[str, str]:
    """``FROM:=TO`` pairs as a mapping; a malformed pair is a one-line error."""
    remaps: dict[str, str] = {}
    for pair in pairs:
        src, sep, dst = pair.partition(':=')
        if not sep or not src or not dst:
            sys.stderr.write(f'{prog}: --remap expects FROM:=TO, got {pair!r}\n')
            raise SystemExit(2)
        remaps[src] = dst
    return remaps
