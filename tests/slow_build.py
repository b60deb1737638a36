"""Run the evbook command line with a slowed-down write (a test-only hook, set here, never by evbook).

    python tests/slow_build.py SECONDS_PER_STAGE evbook-arguments...

Sets :data:`evbook.io.safefile.HOOK` so that every stage of the output write
(the lock taken, each 64 KiB chunk of the temporary file, the file complete,
the backup link, the rename) pauses, and prints ``stage <name>`` to stderr
first, so a test can kill the process at a known point or make two builds
overlap.
"""

import sys
import time

from evbook.io import safefile


def slow_hook(delay: float):
    """The hook: ``stage <name>`` on stderr, then a pause of ``delay`` seconds (also used by tests/_forkrun.py)."""

    def hook(stage, path):
        sys.stderr.write(f"stage {stage}\n")
        sys.stderr.flush()
        time.sleep(delay)

    return hook


def main():
    safefile.HOOK = slow_hook(float(sys.argv[1]))
    from evbook.cli import main as cli

    cli.main(args=sys.argv[2:], prog_name="evbook")


if __name__ == "__main__":
    main()
