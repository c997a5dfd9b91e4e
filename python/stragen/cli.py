"""The ``stragen`` command line.

One parser with a subcommand per job; each subcommand is one function
``_cmd_<name>(args) -> int``. Today: ``dataset``. (``train``, ``plan``,
``plot`` and ``thesis`` will join it.)

User errors (bad arguments, invalid parameters, unwritable paths) print one
line, ``stragen: error: ...``, to stderr and return exit code 2, without a
traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

__all__ = ["main", "build_parser"]


class UsageError(Exception):
    """A user error: reported in one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser that raises :class:`UsageError` instead of exiting."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {value}")
    return value


def _non_negative_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value >= 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text}")
    return value


# ------------------------------------------------------------ subcommands

_ROBOTS = ("two-link", "puma560")


def _cmd_dataset(args: argparse.Namespace) -> int:
    """``stragen dataset two-link|puma560 --seed N --out FILE [--plot PNG]``."""
    from stragen import datasets

    if args.robot == "two-link":
        if args.min_dist is not None:
            raise UsageError("--min-dist applies to puma560 only")
        ds = datasets.two_link(seed=args.seed, degrees=args.degrees)
    else:
        kwargs = {} if args.min_dist is None else {"min_dist": args.min_dist}
        ds = datasets.puma560(seed=args.seed, degrees=args.degrees, **kwargs)
    ds.save(args.out)
    print(f"wrote {args.out}: {ds.n_rows} rows x {ds.n_columns} columns ({', '.join(ds.groups)})")
    if args.plot is not None:
        from stragen import plot

        fig = plot.dataset_figure(ds)
        fig.savefig(args.plot, dpi=150)
        print(f"wrote {args.plot}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``stragen`` argument parser, one subparser per subcommand."""
    from stragen import __version__

    parser = _Parser(
        prog="stragen",
        description="Growing self-organizing networks that map a robot's state space.",
    )
    parser.add_argument("--version", action="version", version=f"stragen {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser(
        "dataset",
        help="generate a thesis dataset (.npz) and optionally plot it",
        description="Generate the two-link (thesis 2.2.3) or PUMA 560 (thesis 2.3.3) dataset.",
    )
    p.add_argument("robot", choices=_ROBOTS, help="which dataset")
    p.add_argument("--seed", type=_non_negative_int, default=0, help="random seed (default 0)")
    p.add_argument("--out", required=True, metavar="FILE.npz", help="output file")
    p.add_argument("--plot", metavar="FILE.png", help="also write a scatter plot of the effector positions")
    p.add_argument("--degrees", action="store_true", help="record angles in degrees (default radians)")
    p.add_argument(
        "--min-dist",
        type=_non_negative_float,
        default=None,
        metavar="X",
        help="puma560: minimum distance between kept effector positions (default 0.15)",
    )
    p.set_defaults(handler=_cmd_dataset)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``stragen`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (``sys.argv[1:]`` by default).

    Returns
    -------
    int
        0 on success, 2 on a user error (one line on stderr), 130 when
        interrupted.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        handler: Callable[[argparse.Namespace], int] = args.handler
        return handler(args)
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    except (UsageError, ValueError, OSError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
            message = f"{exc.strerror}: {exc.filename}"
        print(f"stragen: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stragen: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
