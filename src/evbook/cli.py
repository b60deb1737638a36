"""The evbook command line: parses arguments and calls the library.

Every user error is an :class:`~evbook.errors.EvbookError`, printed as one
line on stderr with a non-zero exit code, never a traceback. Usage errors
(an unknown option, a bad value, a missing argument) follow the same
convention: ``evbook: error: <command>: <what is wrong> (see evbook <command>
--help)``, exit 2, instead of click's three-line usage block.
"""

from __future__ import annotations

import atexit
import gc
import sys
from pathlib import Path

import click

from .errors import EvbookError
from .version import __version__


def _one_line(text) -> str:
    return " ".join(str(text).split())


#: The cyclic garbage collector's thresholds for a command (Python's default is (700, 10, 10)). A command holds
#: a few hundred thousand live objects (a workbook's cells, the formulas' closures) that are not garbage, and
#: the default schedule scans them again and again: on the F-150, median of 3 whole processes, `check`
#: 1.43 s -> 1.21 s, `snapshot` 1.29 -> 1.13 s, `diff` 1.60 -> 1.32 s, `build` 1.00 -> 0.98 s; peak memory
#: 106.8 -> 108.1 MB for check, 61.2 -> 61.5 MB for select (gc off entirely: 112 MB, no faster).
#: Cycles are still collected, less often.
GC_THRESHOLDS = (50_000, 20, 20)
_freeze_at_exit = []


def _tune_gc() -> None:
    """Set :data:`GC_THRESHOLDS`, and freeze every object at exit (once a process): the interpreter's last
    collection then skips what the command leaves (the memory goes back with the process), 0.1 s of a 1.0 s
    `check` of the F-150 (median of 3, whole process). atexit runs its functions last registered first: this
    one, registered before the command, runs after every handler the command adds."""
    gc.set_threshold(*GC_THRESHOLDS)
    if not _freeze_at_exit:
        _freeze_at_exit.append(atexit.register(gc.freeze))


def _fail(exc: EvbookError):
    click.echo(f"evbook: error: {_one_line(exc)}", err=True)
    sys.exit(exc.exit_code)


class _OneLineGroup(click.Group):
    """A click group whose usage errors, and OS errors nobody caught, are one line on stderr, exit 2."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        _tune_gc()
        try:
            rv = super().main(args=args, prog_name=prog_name or "evbook", complete_var=complete_var,
                              standalone_mode=False, **extra)
        except click.exceptions.Exit as exc:
            sys.exit(exc.exit_code)
        except click.UsageError as exc:
            cmd = exc.ctx.command_path if exc.ctx is not None else "evbook"
            where = cmd[len("evbook"):].strip() if cmd.startswith("evbook") else cmd
            hint = f" (see {cmd} --help)"
            click.echo(f"evbook: error: {where + ': ' if where else ''}{_one_line(exc.format_message())}{hint}",
                       err=True)
            sys.exit(2)
        except click.ClickException as exc:
            click.echo(f"evbook: error: {_one_line(exc.format_message())}", err=True)
            sys.exit(exc.exit_code if exc.exit_code else 2)
        except click.Abort:
            click.echo("evbook: error: aborted", err=True)
            sys.exit(1)
        except EvbookError as exc:
            _fail(exc)
        except OSError as exc:          # a read or write the command did not expect to fail
            name = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
            click.echo(f"evbook: error: {name}{_one_line(exc.strerror or exc)}", err=True)
            sys.exit(2)
        except MemoryError:
            click.echo("evbook: error: out of memory (the input is beyond what this machine can hold; see the "
                       "limits in docs/limits.md)", err=True)
            sys.exit(2)
        sys.exit(rv if isinstance(rv, int) else 0)


@click.group(cls=_OneLineGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="evbook")
def main():
    """evbook: requirements workbooks for battery-electric vehicle conversions."""


@main.command()
@click.argument("input_file", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--from", "from_book", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Rebuild from the inputs as they stand in this (edited) workbook instead of a YAML file.")
@click.option("-o", "--output", type=click.Path(path_type=Path), default=None,
              help="Workbook to write (default: output/<input name>.xlsx).")
@click.option("--force", is_flag=True,
              help="Replace an existing workbook whose inputs differ, keeping it as <name>.backup.xlsx.")
@click.option("--no-limit", is_flag=True,
              help="Run studies beyond the stated limits of points and estimated time (see docs/limits.md).")
def build(input_file: Path | None, from_book: Path | None, output: Path | None, force: bool, no_limit: bool):
    """Build the requirements workbook from a vehicle file (YAML) or an edited workbook."""
    from .workbook.build import build_workbook

    try:
        report = build_workbook(input_file, output, from_book=from_book, force=force, no_limit=no_limit)
    except EvbookError as exc:
        _fail(exc)
    for line in report.warnings:
        click.echo(f"evbook: warning: {line}", err=True)
    click.echo(report.summary())


@main.command()
@click.argument("books", nargs=-1, required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--engine", type=click.Choice(["auto", "xleval", "libreoffice", "gnumeric", "formulas"]),
              default="auto", show_default=True,
              help="Engine that recalculates every formula from the file's constants: xleval (auto; evbook's fast "
                   "Excel-formula evaluator, which shares no code with the model; a formula it does not implement "
                   "falls back to LibreOffice), LibreOffice headless, Gnumeric (ssconvert --recalc), or the slower "
                   "pure-Python formulas package.")
@click.option("--rtol", type=click.FloatRange(min=0), default=1e-9, show_default=True,
              help="Relative tolerance of the comparisons.")
def check(books: tuple, engine: str, rtol: float):
    """What changed in a workbook since its build: inputs typed differently, stale results, problems.

    Formulas are compared by meaning with those this workbook's build wrote, recalculated with an
    independent engine and compared with the cached values and the Python model.
    Exit 0 when all agree, 1 when results are stale or something disagrees, 2 when the file cannot be read
    (with several workbooks: the highest of their codes, each reported).
    """
    from .verify.check import check_workbook, report_or_failed
    from .verify.processes import Failed, in_processes

    if len(books) == 1:
        try:
            report = check_workbook(books[0], engine=engine, rtol=rtol)
        except EvbookError as exc:
            _fail(exc)
        click.echo(report.text())
        sys.exit(0 if report.ok else 1)
    code = 0
    for report in in_processes(report_or_failed, [(book, engine, rtol) for book in books]):
        if isinstance(report, Failed):
            click.echo(f"evbook: error: {report.line()}", err=True)
            code = max(code, report.exit_code)
            continue
        click.echo(report.text())
        code = max(code, 0 if report.ok else 1)
    sys.exit(code)


@main.command()
@click.argument("book", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Input file to write (default: print to standard output).")
@click.option("--force", is_flag=True, help="Replace an existing output file.")
def export(book: Path, output: Path | None, force: bool):
    """Write the inputs of a workbook, as they now stand, as an input file (YAML)."""
    from .io.export import to_yaml
    from .io.safefile import write_text_file
    from .workbook.readback import read_inputs

    try:
        inp = read_inputs(book)
        text = to_yaml(inp, header=f"Exported by evbook {__version__} from {book.name}")
        if output is None:
            click.echo(text, nl=False)
            return
        if output.suffix.lower() not in (".yaml", ".yml"):
            raise EvbookError(f"output {output}: an input file must end in .yaml or .yml")
        write_text_file(text, output, force=force, inputs=[("workbook", book)])
    except EvbookError as exc:
        _fail(exc)
    click.echo(f"wrote {output}")


@main.command()
@click.argument("old", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("new", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--write-golden", is_flag=True,
              help="Instead of comparing: write the snapshot of NEW (a vehicle .yaml, built in a temporary folder, "
                   "or a workbook) to the file OLD (review the change before committing it).")
@click.option("--rtol", type=click.FloatRange(min=0), default=1e-9, show_default=True,
              help="Ignore relative changes of numbers up to this tolerance.")
@click.option("--format", "fmt", type=click.Choice(["text", "markdown", "json"]), default="text", show_default=True,
              help="Output format (markdown and json for CI comments and tools).")
@click.option("--max-rows", type=click.IntRange(min=0), default=None, help="Show at most this many changes (text and markdown).")
def diff(old: Path, new: Path, rtol: float, fmt: str, max_rows: int | None, write_golden: bool):
    """Compare the computed cells of two workbooks: defined names, then formula and Python-computed cells.

    Exit 0 when nothing changed, 1 when something did, 2 on unreadable input.
    With --write-golden: OLD is the snapshot file to write, NEW its source.
    """
    from .verify.diff import run_diff
    from .verify.diff import write_golden as write_snapshot

    if write_golden:
        try:
            path = write_snapshot(old, new)
        except EvbookError as exc:
            _fail(exc)
        click.echo(f"wrote {path}")
        return
    try:
        text, code = run_diff(old, new, rtol=rtol, fmt=fmt, max_rows=max_rows)
    except EvbookError as exc:
        _fail(exc)
    click.echo(text, nl=not text.endswith("\n"))
    from .verify.engines import cached_values

    for path in (old, new):
        missing = sum(v is None for v in cached_values(path).values())
        if missing:
            click.echo(f"evbook: note: {path}: {missing} formula cells carry no cached value (saved without "
                       "recalculation): they show as empty; recalculate it (open and save in Excel or LibreOffice) "
                       "or compare evbook build --from copies", err=True)
    sys.exit(code)


def _existing_snapshot(target: Path) -> str:
    """The text of an existing snapshot file ``target`` (any version of evbook's: its first line says so); a
    file that is not one, or not UTF-8 text, is an EvbookError naming it: ``snapshot -o`` never replaces it."""
    from .verify.values import SNAPSHOT_HEADER

    try:
        text = target.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise EvbookError(f"{target}: exists and is not a snapshot ({exc.__class__.__name__}); "
                          "give another -o or remove it") from None
    if not text.startswith(SNAPSHOT_HEADER):
        raise EvbookError(f"{target}: exists and is not an evbook snapshot; give another -o or remove it")
    return text


@main.command()
@click.argument("sources", nargs=-1, required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Snapshot file to write or check, '-' for standard output (default: <name>.values.tsv beside "
                   "each source; only with one source).")
@click.option("--check", "check_only", is_flag=True,
              help="Write nothing: exit 1 when a snapshot no longer matches its source, one line per difference.")
@click.option("--rtol", type=click.FloatRange(min=0), default=1e-9, show_default=True,
              help="With --check: relative tolerance of numbers (the file keeps 12 significant digits).")
@click.option("--hook", is_flag=True,
              help="As a pre-commit hook: skip files that are not vehicle files (no vehicle: block), exit 1 when a "
                   "snapshot was written (a hook that changes a file fails, so that the change is reviewed).")
def snapshot(sources: tuple, output: Path | None, check_only: bool, rtol: float, hook: bool):
    """Write the results of vehicles (YAML, or workbooks) by defined name as a text file to commit beside them.

    One tab-separated line per defined name, sorted: kind (input, formula, python), value recomputed (never a
    cached value), unit, cell, value as typed; a range on one line (n, first, last, min, max, mean). No date,
    no path: the same vehicle gives the same file. Exit 0 written or up to date, 1 stale (--check), 2 bad input.
    """
    from .io.safefile import write_text_file
    from .verify.processes import in_processes
    from .verify.values import check_snapshot, default_snapshot_path, snapshot_text, values_from, values_or_failed

    if output is not None and len(sources) > 1:
        _fail(EvbookError("-o names one snapshot file: give one source, or none of -o for <name>.values.tsv "
                          "beside each"))
    stale = written = 0
    if hook:
        from .verify.repo import vehicle_paths

        sources = tuple(Path(p) for p in vehicle_paths(Path("."), [str(p) for p in sources]))
    try:
        if check_only and str(output) == "-":
            raise EvbookError("--check compares with a snapshot file: -o - has none")
        # every source's results at once (in processes), then each written or checked in order
        for source, fresh in zip(sources, in_processes(values_or_failed, sources)):
            target = output or default_snapshot_path(source)
            if check_only:
                diffs = check_snapshot(target, source, rtol=rtol, fresh=fresh)
                if diffs:
                    stale += 1
                    click.echo(f"{target}: STALE: {len(diffs)} line{'s differ' if len(diffs) != 1 else ' differs'} from "
                               f"{source} (refresh: evbook snapshot {source} -o {target})")
                    for line in diffs:
                        click.echo(f"  {line}")
                else:
                    click.echo(f"{target}: up to date with {source}")
                continue
            text = snapshot_text(values_from(fresh))
            if str(target) == "-":
                click.echo(text, nl=False)
                continue
            if target.exists():
                old = _existing_snapshot(target)      # replaces only a snapshot: any other file, one line, untouched
                if old == text:
                    click.echo(f"{target}: up to date")
                    continue
            write_text_file(text, target, force=True, inputs=[("source", Path(source))])
            written += 1
            click.echo(f"wrote {target} ({text.count(chr(10)) - 5} names)")
    except EvbookError as exc:
        _fail(exc)
    sys.exit(1 if stale or (hook and written) else 0)


@main.command()
@click.argument("book", type=click.Path(path_type=Path))
def textconv(book: Path):
    """Print a workbook's results by defined name for git diff (a textconv driver); always exit 0.

    The same text as evbook snapshot, values recomputed (also for a file saved without cached values). A file
    that cannot be read gives one line saying so, and exit 0, so that git diff goes on. Set up with
    '*.xlsx diff=evbook' in .gitattributes and git config diff.evbook.textconv 'evbook textconv'.
    """
    from .verify.values import textconv as convert

    click.echo(convert(book), nl=False)
    sys.exit(0)


def _review_options(f):
    """The options evbook review and evbook review-repo share."""
    for opt in reversed([
        click.option("--format", "fmt", type=click.Choice(["text", "markdown", "json"]), default="text",
                     show_default=True, help="What to print on standard output."),
        click.option("--markdown", "markdown_out", type=click.Path(dir_okay=False, path_type=Path), default=None,
                     help="Also write the markdown report to this file (e.g. for a pull-request comment)."),
        click.option("--json", "json_out", type=click.Path(dir_okay=False, path_type=Path), default=None,
                     help="Also write the JSON report (with its schema_version) to this file."),
        click.option("--max-bytes", type=click.IntRange(min=1000), default=None,
                     help="Bound of the markdown report in UTF-8 bytes, whole table rows only, the least important "
                          "parts cut first (default 60000: a pull-request comment holds 65,536 characters)."),
        click.option("--fail-on", "fail_on", multiple=True,
                     help="What makes the exit code 1, comma-separated or repeated: regressions (default: a verdict "
                          "turned FAIL, MISSED or STALE, or went away), verdicts (any verdict changed), inputs, "
                          "outputs (a headline output beyond its tolerance), any, never."),
        click.option("--tolerances", "tol_file", type=click.Path(dir_okay=False, path_type=Path), default=None,
                     help="Tolerance file (YAML: default, units, names, each {abs: X, rel: Y}); review-repo reads "
                          "evbook-tolerances.yaml at the repository root when there is one."),
        click.option("--tol", "tol_specs", multiple=True,
                     help="A tolerance: NAME=abs:X,rel:Y, unit:UNIT=abs:X or default=rel:Y (repeatable; after "
                          "the file). Default rel 1e-6, abs 0: changed when |new - old| > max(abs, rel*max(|old|, |new|))."),
    ]):
        f = opt(f)
    return f


def _review_setup(fail_on, tol_file, tol_specs, root=None):
    from .verify.review import DEFAULT_FAIL_ON, REPO_FAIL_ON, Tolerances, parse_fail_on

    chosen = parse_fail_on(fail_on, REPO_FAIL_ON if root is not None else DEFAULT_FAIL_ON)
    if tol_file is None and root is not None and (root / "evbook-tolerances.yaml").is_file():
        tol_file = root / "evbook-tolerances.yaml"
    tolerances = Tolerances.from_file(tol_file) if tol_file is not None else Tolerances()
    for spec in tol_specs:
        tolerances.add_option(spec)
    return chosen, tolerances


def _emit(fmt, text_of, markdown_out, json_out):
    from .io.safefile import write_text_file

    for path, kind in ((markdown_out, "markdown"), (json_out, "json")):
        if path is not None:
            write_text_file(text_of(kind), path, force=True)
    click.echo(text_of(fmt), nl=False)


@main.command()
@click.argument("old", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("new", type=click.Path(dir_okay=False, path_type=Path))
@_review_options
def review(old: Path, new: Path, fmt, markdown_out, json_out, max_bytes, fail_on, tol_file, tol_specs):
    """What changed between two versions of a vehicle, in the order a reviewer reads it.

    OLD and NEW: vehicle files (YAML, built in memory), workbooks (every formula recomputed) or snapshots
    (.values.tsv). The report: (a) verdicts that changed, with their margins, (b) inputs typed differently,
    (c) headline outputs old → new, Δ, Δ %, (d) every other named result that changed, (e) names added,
    removed or moved. Exit 0, or 1 per --fail-on, 2 on bad input.
    """
    from .verify.processes import in_processes
    from .verify.review import DEFAULT_MAX_BYTES, exit_code, render_json, render_markdown, render_text, review as rv
    from .verify.values import values_from, values_or_failed

    try:
        chosen, tolerances = _review_setup(fail_on, tol_file, tol_specs)
        old_values, new_values = in_processes(values_or_failed, [old, new])     # the two sides at once
        r = rv(values_from(old_values), values_from(new_values), tolerances)
        _emit(fmt, _renderer(r, chosen, max_bytes or DEFAULT_MAX_BYTES, render_markdown, render_json, render_text),
              markdown_out, json_out)
    except EvbookError as exc:
        _fail(exc)
    sys.exit(exit_code(r, chosen))


def _renderer(report, chosen, bound, markdown, json_, text):
    """``text_of(kind)`` for :func:`_emit`: the report as markdown (within ``bound`` bytes), JSON or text."""
    def text_of(kind):
        if kind == "markdown":
            return markdown(report, chosen, bound)
        if kind == "json":
            return json_(report, chosen)
        return text(report, chosen)
    return text_of


@main.command("review-repo")
@click.argument("paths", nargs=-1)
@click.option("--base", default="origin/main", show_default=True,
              help="The git ref to compare with (a branch, tag or commit).")
@click.option("--repo", "repo", type=click.Path(file_okay=False, path_type=Path), default=Path("."),
              show_default=True, help="A folder of the git working tree.")
@_review_options
def review_repo(paths: tuple, base: str, repo: Path, fmt, markdown_out, json_out, max_bytes, fail_on, tol_file,
                tol_specs):
    """Compare every vehicle file (YAML) and evbook workbook of a git working tree with the same file at --base.

    PATHS: only the vehicles at or under these paths, relative to the working tree's top (all by default).

    Both sides are computed in a temporary folder (the base tree from git archive); one report for all:
    vehicles added, removed, changed (each with the evbook review report) and unchanged, and committed
    snapshots (<name>.values.tsv) that are stale. This is what a CI job runs. Exit 0, 1 per --fail-on
    (default regressions,snapshots), 2 when a vehicle cannot be computed or git fails.
    """
    from .verify.repo import render_repo_json, render_repo_markdown, render_repo_text, review_repo as run
    from .verify.review import DEFAULT_MAX_BYTES

    try:
        chosen, tolerances = _review_setup(fail_on, tol_file, tol_specs, root=repo)
        r = run(repo, base, tolerances, paths=paths)
        _emit(fmt, _renderer(r, chosen, max_bytes or DEFAULT_MAX_BYTES, render_repo_markdown, render_repo_json,
                             render_repo_text), markdown_out, json_out)
    except EvbookError as exc:
        _fail(exc)
    sys.exit(r.exit_code(chosen))


@main.command()
@click.argument("text", nargs=-1, required=True)
@click.option("--year", type=int, default=2022, show_default=True, help="Model year of the EPA test car list.")
@click.option("--pick", type=int, default=None,
              help="Print the vehicle.road_load block of configuration N of the table.")
def donor(text: tuple, year: int, pick: int | None):
    """Find a donor vehicle's measured road load in the EPA test car list.

    TEXT: words of the make, model, drive (2wd, fwd, rwd, awd, 4wd) and test
    weight in lb, e.g. "ford f-150 2wd 5000". Several matches are listed as a
    table (test procedure, fuel); one configuration (or --pick N) prints the
    vehicle.road_load block to paste into an input file. Exit 1 when nothing
    matches.
    """
    from .io.donor import find

    try:
        _, out = find(" ".join(text), year=year, pick=pick)
    except EvbookError as exc:
        _fail(exc)
    click.echo(out, nl=False)


@main.command()
@click.option("--donor", "donor_text", required=True,
              help='Words of the donor in the EPA test car list, as for evbook donor, e.g. "toyota tacoma 2wd 4250".')
@click.option("--pick", type=int, default=None, help="Configuration N of evbook donor's table, when several match.")
@click.option("--year", type=int, default=2022, show_default=True, help="Model year of the EPA test car list.")
@click.option("--name", default=None, help="The vehicle's name (default: the donor's make and model).")
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Vehicle file to write (.yaml or .yml).")
@click.option("--force", is_flag=True, help="Replace an existing file.")
def new(donor_text: str, pick: int | None, year: int, name: str | None, output: Path, force: bool):
    """Write a complete, commented vehicle file for a donor vehicle.

    The donor's measured road load and test weight come from the EPA test car
    list; every other value starts from the paper's F-150 and is marked
    ASSUMPTION. evbook build works on the file at once.
    """
    from .io.newfile import choose, schema_reference, vehicle_text
    from .io.safefile import write_text_file

    try:
        if output.suffix.lower() not in (".yaml", ".yml"):
            raise EvbookError(f"output {output}: a vehicle file must end in .yaml or .yml")
        conf = choose(donor_text, year=year, pick=pick)
        text = vehicle_text(conf, year=year, schema=schema_reference(output), name=name)
        write_text_file(text, output, force=force)
    except EvbookError as exc:
        _fail(exc)
    click.echo(f"wrote {output}: {conf.make} {conf.model}, {conf.drive}, {conf.test_weight_lb:g} lb test weight; "
               f"values marked ASSUMPTION are the paper's F-150 until measured")


@main.command()
@click.argument("input_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--catalogue", "catalogues", multiple=True, type=click.Path(path_type=Path),
              help="A directory of a team's own parts (*.yaml), added to the shipped catalogue; repeatable.")
@click.option("--top", type=click.IntRange(min=1), default=10, show_default=True,
              help="How many of the best combinations to print (and to show on the Selection sheet).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write the whole result as JSON to this file.")
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Workbook to write (.xlsx): the vehicle's workbook, as evbook build writes it, with a Selection "
                   "sheet; with --apply, the vehicle file to write (.yaml).")
@click.option("--apply", "apply_rank", type=click.IntRange(min=1), default=None,
              help="Write the vehicle file (-o NEW.yaml) with the combination of this rank typed in.")
@click.option("--force", is_flag=True, help="Replace an existing output file.")
@click.option("--no-limit", is_flag=True, help="Evaluate more combinations than the stated limit.")
@click.option("--scheduler", metavar="ADDRESS", default=None,
              help="Run the evaluation on the dask.distributed scheduler at this address (tcp://HOST:PORT; "
                   "needs the cluster extra); the same result as one process.")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Run the evaluation on a local dask cluster of N worker processes (needs the cluster extra).")
def select(input_file: Path, catalogues: tuple, top: int, json_out: Path | None, output: Path | None,
           apply_rank: int | None, force: bool, no_limit: bool, scheduler: str | None, workers: int | None):
    """Every catalogue combination of motor, inverter, battery module, series/parallel and charger for a
    vehicle file: compatibility, the vehicle's requirements, and the ranking of those that meet them all."""
    from .io.catalogue import load_catalogue
    from .io.loader import load
    from .io.safefile import write_text_file
    from .model.selection import select as run_select
    from .model.selection import sheet_results
    from .model.selection_apply import applied_vehicle_text
    from .model.selection_report import text_lines, write_json
    from .workbook.build import build_workbook

    try:
        if scheduler is not None and workers is not None:
            raise EvbookError("select: --scheduler and --workers exclude each other; give one")
        if apply_rank is not None and (output is None or output.suffix.lower() not in (".yaml", ".yml")):
            raise EvbookError("select: --apply writes a vehicle file: give -o NEW.yaml")
        if apply_rank is None and output is not None and output.suffix.lower() != ".xlsx":
            raise EvbookError(f"select: output {output}: the workbook must end in .xlsx (a vehicle file: --apply)")
        if apply_rank is not None and output.exists() and not force:
            raise EvbookError(f"{output} exists; not replaced (use --force)")
        for d in catalogues:
            if not d.is_dir():
                raise EvbookError(f"select: --catalogue {d}: no such directory")
        catalogue = load_catalogue(catalogues)
        inputs = load(input_file)
        if scheduler is None and workers is None:
            result = run_select(inputs, catalogue, no_limit=no_limit)
        else:
            from .model.selection_cluster import select_on_cluster

            result = select_on_cluster(inputs, catalogue, no_limit=no_limit, scheduler=scheduler, workers=workers)
        if apply_rank is not None:
            if apply_rank > result.passing:
                raise EvbookError(f"select: --apply {apply_rank}: {result.passing} combinations pass every "
                                  "requirement")
            text = applied_vehicle_text(input_file.read_text(encoding="utf-8"), inputs,
                                        result.ranked[apply_rank - 1], input_file.name)
            write_text_file(text, output, force=force, inputs=[("input file", input_file)])
        elif output is not None:
            report = build_workbook(input_file, output, force=force, no_limit=no_limit,
                                    selection=sheet_results(inputs, result, top))
    except EvbookError as exc:
        _fail(exc)
    for line in text_lines(result, top):
        click.echo(line)
    if json_out is not None:
        write_json(result, json_out)
        click.echo(f"wrote {json_out}")
    if apply_rank is not None:
        click.echo(f"wrote {output}: rank {apply_rank} typed in; evbook build {output} builds it")
    elif output is not None:
        for line in report.warnings:
            click.echo(f"evbook: warning: {line}", err=True)
        click.echo(report.summary())


@main.command()
@click.option("--clear", is_flag=True, help="Remove every entry of the cache.")
def cache(clear: bool):
    """Where evbook's optional cache is, and its size (it is on when EVBOOK_CACHE is 1 or a folder).

    The cache keeps the results of snapshot, review, review-repo and check that follow from a vehicle's
    inputs alone, keyed by those inputs, evbook's code and the installed packages' versions (docs/checking.md).
    """
    from .verify import cache as cache_mod

    folder = cache_mod.cache_folder()
    if folder is None:
        click.echo(f"cache: off (set {cache_mod.ENVIRONMENT}=1 for ~/.cache/evbook, or to a folder)")
        return
    try:
        folder = cache_mod.usable(folder)
    except EvbookError as exc:
        _fail(exc)
    if clear:
        click.echo(f"cache: {folder}: removed {cache_mod.clear(folder)} entries")
        return
    found = cache_mod.entries(folder)
    size = sum(p.stat().st_size for p in found if p.exists())
    click.echo(f"cache: {folder}: {len(found)} entries, {size / 1e6:.1f} MB (at most {cache_mod.MAX_ENTRIES} "
               f"entries kept)")


@main.command()
def schema():
    """Print the JSON Schema (draft 2020-12) of the input file, for editors.

    Point an editor's YAML support at it with a first line
    '# yaml-language-server: $schema=PATH' in the vehicle file (the templates
    point at docs/evbook.schema.json, which equals this output).
    """
    from .io.schema import schema_text

    click.echo(schema_text(), nl=False)


@main.command(hidden=True)
@click.option("--write", is_flag=True, help="Rewrite the pages (default: list those that differ, exit 1 if any).")
def reference(write: bool):
    """Regenerate the reference pages of docs/ (input keys, output names, command line) from the code."""
    from .reference import ROOT, pages, write_pages

    if not (ROOT / "docs").is_dir():
        _fail(EvbookError(f"reference: no docs/ folder at {ROOT}: run it from a source checkout of evbook"))
    if write:
        for path in write_pages(main):
            click.echo(f"wrote {path}")
        return
    stale = [rel for rel, text in pages(main).items()
             if not (ROOT / rel).is_file() or (ROOT / rel).read_text(encoding="utf-8") != text]
    for rel in stale:
        click.echo(f"{rel} differs from the code; regenerate: python -m evbook reference --write")
    sys.exit(1 if stale else 0)


if __name__ == "__main__":  # pragma: no cover
    main()
