"""The evbook command line: parses arguments and calls the library.

Every user error is an :class:`~evbook.errors.EvbookError`, printed as one
line on stderr with a non-zero exit code, never a traceback.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from . import __version__
from .errors import EvbookError


def _fail(exc: EvbookError):
    click.echo(f"evbook: error: {exc}", err=True)
    sys.exit(exc.exit_code)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="evbook")
def main():
    """evbook: requirements workbooks for battery-electric vehicle conversions."""


@main.command()
@click.argument("input_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Workbook to write (default: output/<input name>.xlsx).")
def build(input_file: Path, output: Path | None):
    """Build the requirements workbook from a vehicle file (YAML)."""
    from .build import build_workbook

    try:
        report = build_workbook(input_file, output)
    except EvbookError as exc:
        _fail(exc)
    for line in report.warnings:
        click.echo(f"evbook: warning: {line}", err=True)
    click.echo(report.summary())


if __name__ == "__main__":  # pragma: no cover
    main()
