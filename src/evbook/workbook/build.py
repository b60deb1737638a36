"""Build a workbook from an input file: load, compute, render, write."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import EvbookError
from ..io.loader import load
from ..model.pipeline import compute_models
from ..io.limits import MAX_EXISTING_BYTES
from ..io.safefile import backup_path  # noqa: F401 - re-exported (the backup naming lives in io.safefile)
from ..io.safefile import OutputLock, clean_stale, commit, read_existing, refuse_inputs_as_output, resolve_output
from .cell_values import shown
from .readback import input_differences, read_inputs
from .writer import render


@dataclass
class BuildReport:
    """What a build wrote, for the CLI to print."""

    output: Path
    results: dict
    formula_count: int
    warnings: list = field(default_factory=list)
    dynamic: object = None
    acceleration: object = None           # model.acceleration.AccelerationResults
    estimate: object = None       # model.studies.StudyEstimate
    cycles: object = None
    derived: object = None        # physics.derive.DerivedRequirements
    pack: object = None           # model.pack.PackResults, with a pack from cells or modules
    weight: object = None         # model.weight.WeightResults, with a mass budget
    pack_given: str = ""          # the configuration given, e.g. "16S1P"

    def summary(self) -> str:
        r = self.results
        lines = [f"wrote {self.output} ({self.formula_count} formulas)"]
        if self.estimate is not None and self.estimate.points:
            lines.append(f"  studies                 {self.estimate.text()}")
        lines.append(f"  cruise motor power      {r['cruise_motor_power']:10.2f} kW")
        lines.append(f"  cruise battery power    {r['cruise_battery_power']:10.2f} kW")
        lines.append(f"  cruise battery current  {r['cruise_battery_current']:10.1f} A")
        if "range_trip_energy" not in r:
            lines.append("  range                   not computed: no range inputs (a dynamics-only study)")
        else:
            lines.append(f"  trip energy             {r['range_trip_energy']:10.2f} kWh")
            dist = shown("range_max_distance", r)          # the words of its formula where the model has NaN
            lines.append(f"  max distance            {dist:10.1f} km" if isinstance(dist, float)
                         else f"  max distance            {dist}")
            bound = shown("range_distance_bound", r)
            lines.append(f"  distance bound          {bound:10.0f} km" if isinstance(bound, float)
                         else f"  distance bound          {bound}")
            mass = shown("range_required_battery_mass", r)
            lines.append(f"  battery mass needed     {mass:10.1f} kg" if isinstance(mass, float)
                         else f"  battery mass needed     {mass}")
            dse = shown("range_required_specific_energy", r)
            lines.append(f"  specific energy needed  {dse:10.4f} MJ/kg" if isinstance(dse, float)
                         else f"  specific energy needed  {dse}")
        if self.dynamic is not None:
            run = self.dynamic.run
            t = f"{run.time_to_60:10.2f} s" if run.reached else f"  {self.dynamic.time_text}"
            lines.append(f"  0-60 mph time           {t}  (Python, eqs. 17-23)")
            lines.append(f"  traction limited        {run.traction_limited_share * 100:10.1f} % of the run")
            lines.append(f"  peak motor power        {run.peak_motor_power / 1000:10.2f} kW")
            lines.append(f"  peak battery power      {run.peak_battery_power / 1000:10.2f} kW")
            lines.append(f"  peak battery current    {run.peak_battery_current:10.1f} A")
        if self.acceleration is not None:
            for res in self.acceleration.targets:
                t = f"{res.time:10.2f} s" if res.status == 0 else f"  not reached: {res.reason}"
                lines.append(f"  {res.target.label:<22} {t}  (target {res.target.within:g} s: "
                             f"{'PASS' if res.passed else 'FAIL'})")
        if self.derived is not None:
            top = self.derived.top_speed
            lines.append(f"  top speed               {top.speed * 3.6:10.1f} km/h  ({top.limited_by})")
        if self.cycles is not None:
            for row in self.cycles.rows:
                r = row.result
                met = "" if row.following is None else ("  trace met" if row.following.met else "  TRACE MISSED")
                lines.append(f"  cycle {row.cycle.name:<17s} {r.consumption / 3.6:10.1f} Wh/km  "
                             f"{r.range / 1000:7.1f} km{met}")
            if self.cycles.combined is not None:
                lines.append(f"  combined 55/45          {self.cycles.combined / 3.6:10.1f} Wh/km  "
                             f"{self.cycles.combined_range / 1000:7.1f} km")
        if self.pack is not None:
            lines += _pack_lines(self.pack, self.pack_given)
        if self.weight is not None:
            lines += _weight_lines(self.weight)
        return "\n".join(lines)


#: The pack's headline figures a build prints (the review headline's "battery pack from cells" group,
#: :data:`evbook.verify.headline.HEADLINE`): name, words, decimals.
PACK_LINES = (
    ("pack_voltage_full", "pack voltage, full", 1),
    ("pack_voltage_empty", "pack voltage, empty", 1),
    ("pack_voltage_at_peak", "  at peak power (sag)", 1),
    ("pack_energy_usable", "pack energy, usable", 2),
    ("pack_mass", "pack mass", 1),
    ("pack_peak_power", "pack peak power, empty", 1),
    ("pack_cruise_c_rate", "C-rate, cruise", 2),
    ("pack_zero_to_sixty_c_rate", "C-rate, 0-60 mph", 2),
    ("pack_charge_dc_10_80_time", "DC charge 10-80 %", 2),
)

#: The mass budget's headline figures a build prints (the "weight and axle loads" group).
WEIGHT_LINES = (
    ("weight_curb_mass", "curb mass", 0),
    ("weight_curb_front_axle", "  front axle", 0),
    ("weight_curb_rear_axle", "  rear axle", 0),
    ("weight_laden_mass", "laden mass", 0),
    ("weight_laden_front_axle", "  front axle", 0),
    ("weight_laden_rear_axle", "  rear axle", 0),
    ("weight_payload", "payload", 0),
)


def _row_lines(rows, wanted) -> list[str]:
    """One line per wanted row that the sheet has: its value as a person reads it (the row's shown unit)."""
    by_name = {r.name: r for r in rows}
    lines = []
    for name, words, decimals in wanted:
        r = by_name.get(name)
        if r is None:
            continue
        if not isinstance(r.value, (int, float)) or isinstance(r.value, bool):
            lines.append(f"  {words:<23} {r.value}")
            continue
        div, unit = r.shown if r.shown else (1.0, r.unit)
        lines.append(f"  {words:<23} {r.value / div:10.{decimals}f} {unit}")
    return lines


def _pack_lines(pack, given: str) -> list[str]:
    cfg = pack.configuration
    derived = f"{cfg.series}S{cfg.parallel}P" if cfg.feasible else "none meets every requirement"
    lines = [f"  pack, given             {given:>10}",
             f"  pack, derived           {derived:>10}" + (f"  (set by {cfg.sets_size.split(' (')[0]})" if cfg.sets_size else "")]
    return lines + _row_lines(pack.rows, PACK_LINES)


def _weight_lines(weight) -> list[str]:
    return _row_lines(weight.rows, WEIGHT_LINES)


def default_output(input_file: Path) -> Path:
    """``output/<stem>.xlsx`` under the current directory."""
    return Path("output") / f"{Path(input_file).stem}.xlsx"


class OverwriteRefused(EvbookError):
    """The output exists and holds other inputs (an engineer may have edited it)."""

    exit_code = 3


def guard_existing(out: Path, inp, force: bool, data: bytes | None = None, existing: bytes | None = None) -> bool:
    """Refuse to replace a workbook whose inputs differ, unless ``force``; return whether to keep a backup.

    ``existing``: the bytes of the file now at ``out`` (read under the output
    lock by :func:`evbook.io.safefile.read_existing`), None if there is none.
    An existing file that is not a readable evbook workbook (or beyond the
    stated limits) is never replaced without ``force``. A workbook with the
    same inputs but other content (sheets, notes or formulas an engineer
    added) is replaced, but kept as a backup; one identical to the new build
    is replaced without a backup (nothing is lost).
    """
    if existing is None:
        return False
    if data is not None and existing == data:
        return False
    if force:                              # replaced and kept whatever its inputs (or a failure to read them)
        return True
    try:
        old = read_inputs(out, data=existing)
        differences = input_differences(old, inp)
        reason = ("its inputs differ from this build's: " + ", ".join(differences[:8])
                  + (f" and {len(differences) - 8} more" if len(differences) > 8 else "")) if differences else None
    except EvbookError as exc:
        reason = f"it cannot be read back as an evbook workbook ({str(exc).splitlines()[0]})"
    if reason is None:                     # same inputs, other bytes: keep the old file beside
        return True
    raise OverwriteRefused(f"{out} exists and {reason}; not replaced (use --force to replace it, keeping a "
                           f"backup, or -o for another file)")


def build_workbook(input_file=None, output=None, *, from_book=None, force=False, progress=None,
                   no_limit=False, selection=None) -> BuildReport:
    """Load the inputs (a YAML file, or an edited workbook), compute the models, write the workbook.

    The workbook is written to a temporary file in the target folder and renamed
    into place. An existing workbook with other inputs is refused unless
    ``force`` (then kept as a backup beside it). The comparison with the
    existing file and the rename happen under a lock of the output path
    (:class:`evbook.io.safefile.OutputLock`); ``no_limit`` lifts the studies'
    budget (:func:`evbook.io.limits.check_study_budget`). ``selection``
    (:class:`evbook.model.selection.SelectionResults`, from ``evbook select``) adds the Selection sheet to the
    workbook the build writes.
    """
    if (input_file is None) == (from_book is None):
        raise EvbookError("give either an input file or --from BOOK.xlsx")
    if from_book is not None:
        source = Path(from_book)
        inp = read_inputs(source)
    else:
        source = Path(input_file)
        inp = load(source)
    out = Path(output) if output is not None else default_output(source)
    if out.suffix.lower() != ".xlsx":
        raise EvbookError(f"output {out}: the workbook must end in .xlsx")
    target = resolve_output(out)          # a regular file or nothing; a symlink to one is followed
    # the output must not be a file this build reads (a workbook rebuilt --from itself is replaced, kept as a
    # backup: nothing lost)
    read = [("drive-cycle file", Path(c.file)) for c in inp.cycles if getattr(c, "file", None)]
    refuse_inputs_as_output(out, ([] if from_book is not None else [("input file", source)]) + read)
    models = compute_models(inp, progress, no_limit=no_limit)
    models.selection = selection
    results, dynamic = models.results, models.dynamic
    data, book = render(inp, models)
    # under the lock: read the existing file, compare, write, rename -- no second build in between
    with OutputLock(target):
        cleaned = clean_stale(target)
        existing = read_existing(target, MAX_EXISTING_BYTES)
        keep = guard_existing(out, inp, force, data, existing)
        backup = commit(data, target, keep_backup=keep)
    warnings = list(inp.warnings) + cleaned
    if backup is not None:
        warnings.append(f"replaced {out}; the previous file is kept as {backup}")
    if not results.get("range_feasible", True):
        warnings.append(f"requirements.range: {shown('range_required_battery_mass', results)}; "
                        "no battery mass reaches it")
    if dynamic is not None and not dynamic.run.reached:
        warnings.append(f"0-60 mph: {dynamic.time_text}")
    elif dynamic is not None and dynamic.run.time_to_60 > inp.si["requirements_zero_to_sixty"]:
        warnings.append(f"requirements.zero_to_sixty: the simulated 0-60 mph time {dynamic.run.time_to_60:.2f} s "
                        f"misses the {inp.si['requirements_zero_to_sixty']:g} s target")
    if models.acceleration is not None:
        for res in models.acceleration.targets:
            if not res.passed:
                warnings.append(f"requirements.acceleration: {res.target.label}: "
                                + (f"the simulated {res.time:.2f} s misses the {res.target.within:g} s target"
                                   if res.status == 0 else f"not reached: {res.reason}"))
    if models.cycles is not None:
        for row in models.cycles.rows:
            if row.following is not None and not row.following.met:
                warnings.append(f"cycles: the vehicle cannot follow {row.cycle.name} "
                                f"({row.following.missed_steps} steps, {row.following.missed_time:g} s missed)")
        if models.cycles.range_cycle is not None:
            got = models.cycles.by_name(models.cycles.range_cycle).result.range
            if got < inp.si["requirements_range"]:
                warnings.append(f"requirements.range_cycle: the range on {models.cycles.range_cycle} "
                                f"({got / 1000:.1f} km) misses requirements.range "
                                f"({inp.si['requirements_range'] / 1000:.1f} km)")
    given = f"{inp.si['battery_series']}S{inp.si['battery_parallel']}P" if models.pack is not None else ""
    return BuildReport(out, results, book.formulas_written(), warnings, dynamic, models.acceleration,
                       estimate=models.estimate, cycles=models.cycles, derived=models.derived,
                       pack=models.pack, weight=models.weight, pack_given=given)
