"""``human_model_urdf [--height M] [--mass KG] [-o FILE]``: write the model's URDF."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .errors import HumanModelError
from .urdf import human_urdf


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:
        sys.stderr.write(f'{self.prog}: {message}\n')
        raise SystemExit(2)


def main(argv: Sequence[str] | None = None) -> int:
    parser = _Parser(prog='human_model_urdf', description='Write the 49-DOF human model as URDF.')
    parser.add_argument('--height', type=float, default=1.8, help='stature in metres')
    parser.add_argument('--mass', type=float, default=81.4, help='body mass in kg')
    parser.add_argument('-o', '--output', help='file to write (default: stdout)')
    args = parser.parse_args(argv)
    try:
        text = human_urdf(args.height, args.mass)
    except HumanModelError as err:
        sys.stderr.write(f'human_model_urdf: {err}\n')
        return 2
    if args.output:
        try:
            with open(args.output, 'w') as f:
                f.write(text)
        except OSError as err:
            sys.stderr.write(f'human_model_urdf: cannot write {args.output}: {err.strerror}\n')
            return 2
    else:
        sys.stdout.write(text)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
