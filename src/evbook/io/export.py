"""Write inputs as an input file (YAML), values and units as typed.

YAML -> workbook -> YAML gives back the same values and units: every
dimensional value is written as ``"<number> <unit>"`` with the number in its
shortest exact form (``repr``) and the unit text unchanged. A drive cycle of a
CSV file is written as its trace (the workbook holds the trace, not the file).
"""

from __future__ import annotations

from . import inputs as inputs_mod
from .cycle_data import BUNDLED
from .declaration import AXLE_GEAR_KEYS, AXLE_MOTOR_BLOCKS, FILE_ORDER, PART_GROUPS, RATING_KEYS
from .fields import BlockField, PartField, format_number


def _num(x):
    if isinstance(x, float) and x.is_integer() and abs(x) < 1e15:
        return int(x)
    return x


def _cycle_data(spec, cycle) -> str | dict:
    """A ``cycles:`` entry: a bundled cycle by its name, any other as its trace in SI with its source (a CSV
    file's too, by the path as typed): the data a workbook's Cycles sheet holds and gives back, so that the
    build record names the trace the build used, not a path that a check would read again from wherever it
    runs."""
    if isinstance(spec, str) and spec in BUNDLED:
        return spec
    return {"name": cycle.name, "source": spec if isinstance(spec, str) else spec.get("source", "inline"),
            "time_s": [_num(float(x)) for x in cycle.time], "speed_mps": [_num(float(x)) for x in cycle.speed]}


def to_data(inp: inputs_mod.Inputs) -> dict:
    """Nested input-file data (the shape of a parsed YAML file)."""
    data: dict = {"name": inp.name}
    if inp.notes:
        data["notes"] = inp.notes
    for item in inp.items.values():
        f = item.field
        if isinstance(f, (BlockField, PartField)):    # the motor blocks, targets and parts, below
            continue
        node = data
        for part in f.path[:-1]:
            node = node.setdefault(part, {})
        node[f.path[-1]] = item.as_text if item.unit else _num(item.value)
    if inp.fig2_ranges:
        data.setdefault("studies", {}).setdefault("fig2", {})["ranges"] = [it.as_text for it in inp.fig2_ranges]
    specs = inp.studies
    if specs is not None and specs.sweeps:
        sweeps = []
        for sw in specs.sweeps:
            raw = {"name": sw.name, "output": sw.output}
            for axis_name, ax in zip(("x", "y"), sw.axes):
                fmt = format_number
                start, stop = ((f"{fmt(ax.start)} {ax.unit}", f"{fmt(ax.stop)} {ax.unit}") if ax.unit
                               else (_num(ax.start), _num(ax.stop)))
                raw[axis_name] = {"input": ax.key, "start": start, "stop": stop, "points": ax.points}
            sweeps.append(raw)
        data.setdefault("studies", {})["sweeps"] = sweeps
    if specs is not None and specs.sensitivity:
        s = specs.sensitivity
        data.setdefault("studies", {})["sensitivity"] = {
            "step": _num(s.step), "outputs": list(s.outputs),
            "inputs": [inp.field_of(n).key for n in s.inputs]}
    if inp.range_cycle:
        data.setdefault("requirements", {})["range_cycle"] = inp.range_cycle
    if inp.cycle_specs:
        data["cycles"] = [_cycle_data(spec, cycle) for spec, cycle in zip(inp.cycle_specs, inp.cycles)]
    if inp.si.get("vehicle_driven_axle") == "all":
        for block in AXLE_MOTOR_BLOCKS:
            data[block] = _motor_block(inp, block, inp.motors[block.split("_")[0]])
    elif inp.motors:
        data["motor"] = _motor_block(inp, "motor", inp.motor or next(iter(inp.motors.values())))
    if inp.acceleration_given:
        targets: dict = {}
        for (index, key), item in inp.block_items("acceleration").items():
            targets.setdefault(index, {})[key] = item.as_text
        data.setdefault("requirements", {})["acceleration"] = [targets[i] for i in sorted(targets)]
    if inp.budget is not None:
        for group in PART_GROUPS:
            parts = [p for p in inp.budget.parts if p.group == group]
            data["conversion"][group] = [{"item": p.item, "mass": p.mass.as_text, "position": p.position.as_text,
                                          **({"source": p.source} if p.source else {})} for p in parts]
    return {k: data[k] for k in FILE_ORDER if k in data}          # in the templates' order


def _table_motor(m: inputs_mod.MotorCurve) -> dict:
    motor = {}
    if m.description:
        motor["description"] = m.description
    motor["speed_unit"] = m.speed_unit
    motor["torque_unit"] = m.torque_unit
    motor["curve"] = [[_num(v) for v in row] for row in m.rows]
    return motor


def _motor_block(inp: inputs_mod.Inputs, block: str, motor) -> dict:
    """A motor block as typed: a table motor's rows, or a datasheet motor's items (and an axle's gear)."""
    items = inp.block_items(block)
    if isinstance(motor, inputs_mod.MotorCurve):
        out = _table_motor(motor)
    else:
        out = {"description": motor.description} if motor.description else {}
        for key in ("peak_torque", "peak_power", "max_speed"):
            out[key] = items[key].as_text
        if motor.efficiency_typed is not None:
            out["efficiency"] = [[f"{format_number(v)} {unit}".strip(), _num(e)]
                                 for (v, unit, _), e in zip(motor.efficiency_typed, motor.efficiency_value)]
        else:
            out["efficiency"] = _num(items["efficiency"].value)
    for key in AXLE_GEAR_KEYS:
        if key in items:
            out[key] = _num(items[key].value)
    for key in RATING_KEYS:
        if key in items:
            out[key] = items[key].as_text
    return out


def to_yaml(inp: inputs_mod.Inputs, header: str | None = None) -> str:
    """The inputs as YAML text."""
    import yaml

    class Dumper(yaml.SafeDumper):
        """Writes table rows in flow style: ``- [0, 350, 0.7]``."""

    def represent_list(dumper, data):
        flow = all(not isinstance(v, (list, dict)) for v in data)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)

    Dumper.add_representer(list, represent_list)
    # text kept as written by the loader (evbook.io.inputs.AmbiguousText) is text; the representer quotes it
    # where a YAML 1.1 reader would take it for something else ('2021-03-04', 'yes')
    Dumper.add_multi_representer(str, yaml.representer.SafeRepresenter.represent_str)
    text = yaml.dump(to_data(inp), Dumper=Dumper, sort_keys=False, allow_unicode=True, width=100)
    if header:
        text = "".join(f"# {line}\n" for line in header.splitlines()) + text
    return text
