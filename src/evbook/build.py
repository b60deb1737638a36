"""Build a workbook from an input file: load, compute, render, write."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from . import inputs as inputs_mod
from . import model
from .errors import EvbookError, InputError


@dataclass
class BuildReport:
    """What a build wrote, for the CLI to print."""

    output: Path
    results: dict
    formula_count: int
    warnings: list = field(default_factory=list)

    def summary(self) -> str:
        r = self.results
        lines = [f"wrote {self.output} ({self.formula_count} formulas)"]
        lines.append(f"  cruise motor power      {r['cruise_motor_power']:10.2f} kW")
        lines.append(f"  cruise battery power    {r['cruise_battery_power']:10.2f} kW")
        lines.append(f"  cruise battery current  {r['cruise_battery_current']:10.1f} A")
        lines.append(f"  trip energy             {r['range_trip_energy']:10.2f} kWh")
        lines.append(f"  max distance            {r['range_max_distance']:10.1f} km")
        bound = r["range_distance_bound"]
        lines.append(f"  distance bound          {bound:10.0f} km" if isinstance(bound, float)
                     else f"  distance bound          {bound}")
        mass = r["range_required_battery_mass"]
        lines.append(f"  battery mass needed     {mass:10.1f} kg" if isinstance(mass, float)
                     else f"  battery mass needed     {mass}")
        lines.append(f"  specific energy needed  {r['range_required_specific_energy']:10.4f} MJ/kg")
        return "\n".join(lines)


def default_output(input_file: Path) -> Path:
    """``output/<stem>.xlsx`` beside the current directory."""
    return Path("output") / f"{Path(input_file).stem}.xlsx"


def build_workbook(input_file, output=None) -> BuildReport:
    """Load ``input_file``, compute the models, write the workbook atomically."""
    from .workbook import render, write_atomic

    input_file = Path(input_file)
    inp = inputs_mod.load(input_file)
    out = Path(output) if output is not None else default_output(input_file)
    if out.suffix.lower() != ".xlsx":
        raise EvbookError(f"output {out}: the workbook must end in .xlsx")
    results = model.steady_state(inp.si)
    if not results["range_road_load"] > 0:
        raise InputError("requirements.average_grade",
                         f"the trip descends so steeply that its road load is {results['range_road_load']:.0f} N "
                         "at the range speed; the range model (eqs. 6-16) needs a positive road load",
                         line=inp.items["requirements_average_grade"].line, source=inp.source)
    data, book = render(inp, results)
    try:
        write_atomic(data, out)
    except OSError as exc:
        raise EvbookError(f"cannot write {out}: {exc.strerror or exc}") from None
    warnings = []
    if not results["range_feasible"]:
        warnings.append(f"requirements.range: {results['range_required_battery_mass']}; no battery mass reaches it")
    return BuildReport(out, results, book.formula_count, warnings)
