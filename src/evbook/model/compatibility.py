"""Compatibility of catalogue parts: the rules that reject a combination before any requirement is computed.

Beyond the paper (W. Zhan et al., Proc. WCECS 2009, Vol. II, sizes one motor and one battery from the
requirements; it does not choose parts). A combination (:class:`Combination`) is a motor or drive unit, the
inverter that drives it (None: the unit's own, integrated one), a battery module with the pack's ``series`` x
``parallel`` count, and a charger (None: none chosen). :func:`rejections` gives every reason it cannot work, each a
:class:`Reason`: a short code (:data:`CODES`) and one sentence with the numbers and units. A combination with
no reason goes on to the requirements (the vehicle model); these rules do not rank.

The pack is the closed forms of :mod:`evbook.physics.pack` (a Thevenin source of S x P modules): full
``V_full = S V_max``, empty ``V_empty = S V_min`` (open circuit), resistance ``R = S R_module / P``, mass
``S P m (1 + f_pack)``. The load is the motor's peak power at the battery, ``P_e = P_peak / eta`` (eta: the
motor's efficiency, 1 where the part gives none), drawn from the empty pack, the worst case: its current
``I = 2 P_e / (V_empty + sqrt(V_empty^2 - 4 R P_e))`` (:func:`evbook.physics.pack.current_at_power`) and the
terminal voltage it leaves, ``U = V_empty - I R``. A module without an internal resistance has no sag (U =
V_empty), which is optimistic. Plain keys are used throughout (the lower end of a donor-dependent rating, the
verified limit rather than the label), as the catalogue's README says.

All functions are pure and SI (V, A, ohm, W, kg). A rule whose data a part lacks is not applied (no current
rule without a current rating): the absence of a reason is not proof of compatibility.

The mass rule applies to a vehicle with a mass budget only (:class:`AxleLimits`): the combination's pack and
parts take the place of the budget's battery and added parts, and the laden vehicle's mass and static axle loads
(:func:`evbook.physics.mass_budget.axle_loads`) must stay within the GVWR and the axle ratings.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from itertools import product

from ..io.catalogue import Catalogue, Charger, Inverter, Module, Motor
from ..physics.mass_budget import axle_loads
from ..physics.pack import current_at_power, loaded_voltage, pack_mass, pack_resistance, pack_voltage

PAIRING = "pairing"
FULL_OVER_INVERTER = "full-over-inverter"
FULL_OVER_MOTOR = "full-over-motor"
EMPTY_UNDER_INVERTER = "empty-under-inverter"
EMPTY_UNDER_MOTOR = "empty-under-motor"
PACK_POWER = "pack-power"
BATTERY_CURRENT = "battery-current"
PHASE_CURRENT = "phase-current"
CHARGER_WINDOW = "charger-window"
MASS = "mass"

#: code -> what it rejects, in the order the rules run
CODES = {
    PAIRING: "the inverter is not known to drive the motor",
    FULL_OVER_INVERTER: "pack voltage at full charge above the inverter's maximum",
    FULL_OVER_MOTOR: "pack voltage at full charge above the motor's (or drive unit's) maximum",
    PACK_POWER: "the empty pack cannot deliver the motor's peak power at all",
    EMPTY_UNDER_INVERTER: "pack voltage when empty, under the peak load's sag, below the inverter's minimum",
    EMPTY_UNDER_MOTOR: "pack voltage when empty, under the peak load's sag, below the motor's (or drive unit's) "
                       "minimum",
    BATTERY_CURRENT: "battery current of the motor's peak power, empty pack, above the inverter's rating",
    PHASE_CURRENT: "phase current of the motor's peak torque above the inverter's rating",
    CHARGER_WINDOW: "the pack's empty-to-full voltage outside the charger's DC window",
    MASS: "the laden vehicle with the pack and parts above its GVWR or an axle rating (a mass budget)",
}


class Reason:
    """Why a combination is rejected: ``code`` (a key of :data:`CODES`) and one sentence with numbers and units,
    :attr:`message`. The sentence may be given as a function that writes it: it is written when first read (a
    selection counts the codes of some 240,000 combinations of the F-150 and reads none of their sentences;
    writing them all took a third of its time). Equal, hashed and pickled as ``(code, message)``."""

    __slots__ = ("code", "_message")

    def __init__(self, code: str, message):
        self.code = code
        self._message = message

    @property
    def message(self) -> str:
        if callable(self._message):
            self._message = self._message()
        return self._message

    def __eq__(self, other):
        return isinstance(other, Reason) and (self.code, self.message) == (other.code, other.message)

    def __hash__(self):
        return hash((self.code, self.message))

    def __repr__(self):
        return f"Reason(code={self.code!r}, message={self.message!r})"

    def __reduce__(self):
        return Reason, (self.code, self.message)


@dataclass(frozen=True)
class Combination:
    """Parts of one candidate: ``inverter`` None for a unit with its inverter integrated, ``charger`` None for no
    charger chosen; the pack is ``series`` x ``parallel`` modules."""

    motor: Motor
    inverter: Inverter | None
    module: Module
    series: int
    parallel: int
    charger: Charger | None = None


@dataclass(frozen=True)
class Pack:
    """The pack of a combination [SI]: voltages full and empty (open circuit) [V], resistance [ohm], mass [kg]."""

    module: Module
    series: int
    parallel: int
    full_voltage: float
    empty_voltage: float
    resistance: float
    mass: float


@dataclass(frozen=True)
class Load:
    """The motor's peak load on the empty pack: power at the battery [W], current [A] and terminal voltage [V]
    (both nan where the pack cannot deliver the power: beyond its matched-load power ``V_empty^2 / 4R``)."""

    power: float
    current: float
    voltage: float


def pack_of(module: Module, series: int, parallel: int, packaging_mass_fraction: float = 0.0) -> Pack:
    """The pack of ``series`` x ``parallel`` modules (:mod:`evbook.physics.pack`): ``S V_max``, ``S V_min``,
    ``S R / P`` (0 where the module gives no internal resistance) and ``S P m (1 + f_pack)``."""
    r_module = module.internal_resistance or 0.0
    return Pack(module, series, parallel,
                full_voltage=pack_voltage(series, module.max_voltage),
                empty_voltage=pack_voltage(series, module.min_voltage),
                resistance=pack_resistance(series, parallel, r_module),
                mass=pack_mass(series, parallel, module.mass, packaging_mass_fraction))


def peak_load(motor: Motor, pack: Pack) -> Load:
    """The motor's peak power at the battery, ``P_e = P_peak / eta`` [W] (eta the motor's full-load efficiency,
    which for a drive unit includes its inverter; 1 where not given), drawn from the empty pack: the current
    :func:`evbook.physics.pack.current_at_power` [A] and the terminal voltage ``V_empty - I R``
    (:func:`evbook.physics.pack.loaded_voltage`) [V]. The empty pack is the worst case: the lowest voltage, so
    the highest current and the deepest sag."""
    power = motor.peak_power / (motor.efficiency or 1.0)
    current = current_at_power(power, pack.empty_voltage, pack.resistance)
    return Load(power, current, loaded_voltage(pack.empty_voltage, pack.resistance, current))


def num(x: float) -> str:
    """A number for a sentence: four significant digits, no exponent."""
    return f"{x:.0f}" if abs(x) >= 1000 else f"{x:.4g}"


def _kind(part) -> str:
    return part.kind.replace("_", " ")


def _ids(ref) -> str:
    return ref if isinstance(ref, str) else (", ".join(ref) if ref else "none")


def pairing_reasons(motor: Motor, inverter: Inverter | None) -> list[Reason]:
    """The inverter must be known to drive the motor: listed in the motor's ``inverter``, or the motor in the
    inverter's ``drives``, or the inverter general-purpose (``drives: any``). An OEM inverter runs its own motor
    only (its firmware holds that motor's parameters, its position sensor, its protocol); a general-purpose one is
    parameterised for any. A unit with an integrated inverter takes none, and a bare motor needs one."""
    if motor.integrated:
        if inverter is None:
            return []
        return [Reason(PAIRING, lambda: f"the {_kind(motor)} {motor.id} has its inverter integrated; "
                                        f"it takes no inverter {inverter.id}")]
    if inverter is None:
        return [Reason(PAIRING, lambda: f"the {_kind(motor)} {motor.id} needs an inverter (its inverter: "
                                        f"{_ids(motor.inverter)})")]
    if inverter.drives == "any" or inverter.id in motor.inverter or motor.id in inverter.drives:
        return []
    return [Reason(PAIRING, lambda: f"the inverter {inverter.id} is not known to drive the {_kind(motor)} {motor.id} "
                                    f"(the motor runs with: {_ids(motor.inverter)}; the inverter drives: "
                                    f"{_ids(inverter.drives)})")]


def _windows(motor: Motor, inverter: Inverter | None):
    """``[(code suffix, part, v_min, v_max)]``: the inverter's DC window and the motor's (or drive unit's)."""
    out = []
    if inverter is not None:
        out.append(("inverter", inverter, inverter.voltage_min, inverter.voltage_max))
    out.append(("motor", motor, motor.voltage_min, motor.voltage_max))
    return out


def full_voltage_reasons(pack: Pack, motor: Motor, inverter: Inverter | None) -> list[Reason]:
    """The pack at full charge, ``V_full = S V_max`` [V], at most the inverter's and the motor's maximum DC
    voltage: above it the DC-link capacitors and the power switches are over their rated voltage (an inverter
    trips or fails; the catalogue's maxima are those ratings or the highest voltage the unit is known to run at).
    A drive unit's integrated inverter is its own window (``full-over-motor``)."""
    out = []
    for role, part, _, v_max in _windows(motor, inverter):
        if v_max is not None and pack.full_voltage > v_max:
            code = FULL_OVER_INVERTER if role == "inverter" else FULL_OVER_MOTOR
            out.append(Reason(code, lambda part=part, v_max=v_max: (
                f"the pack full, {pack.series} x {num(pack.module.max_voltage)} V = {num(pack.full_voltage)} V, "
                f"is above the {_kind(part)} {part.id}'s maximum {num(v_max)} V")))
    return out


def empty_voltage_reasons(pack: Pack, motor: Motor, inverter: Inverter | None, load: Load | None = None
                          ) -> list[Reason]:
    """The pack when empty under the motor's peak load, ``U = S V_min - I R`` [V] (:func:`peak_load`), at least
    the inverter's and the motor's minimum: below it the inverter cuts or limits power (the Nissan Leaf's
    "Voltage Low (<240V)") and a motor cannot reach its rated speed at full torque (back-EMF). Where the empty
    pack cannot deliver the power at all (``P_e > V_empty^2 / 4R``, the matched-load maximum of a Thevenin
    source) that is ``pack-power`` and the open-circuit ``V_empty`` is checked instead. ``load``: the motor's
    :func:`peak_load` on ``pack``, if already computed."""
    load = load or peak_load(motor, pack)
    out = []
    if not math.isfinite(load.current):
        p_max = pack.empty_voltage ** 2 / (4.0 * pack.resistance)
        out.append(Reason(PACK_POWER, lambda: f"the pack empty cannot deliver the motor's {num(load.power / 1e3)} kW "
                                              f"at the battery: at most {num(pack.empty_voltage)} V^2 / (4 x "
                                              f"{num(pack.resistance)} ohm) = {num(p_max / 1e3)} kW"))
        voltage = pack.empty_voltage

        def how():
            return f"{pack.series} x {num(pack.module.min_voltage)} V (open circuit)"
    elif pack.resistance > 0:
        voltage = load.voltage

        def how():
            return f"{pack.series} x {num(pack.module.min_voltage)} V - {num(load.current)} A x {num(pack.resistance)} ohm"
    else:
        voltage = load.voltage

        def how():
            return f"{pack.series} x {num(pack.module.min_voltage)} V (no resistance given)"
    for role, part, v_min, _ in _windows(motor, inverter):
        if v_min is not None and voltage < v_min:
            code = EMPTY_UNDER_INVERTER if role == "inverter" else EMPTY_UNDER_MOTOR
            out.append(Reason(code, lambda part=part, v_min=v_min: (
                f"the pack empty at the motor's {num(load.power / 1e3)} kW peak, {how()} = {num(voltage)} V, "
                f"is below the {_kind(part)} {part.id}'s minimum {num(v_min)} V")))
    return out


def current_reasons(pack: Pack, motor: Motor, inverter: Inverter | None, load: Load | None = None) -> list[Reason]:
    """Currents against the inverter's ratings, where both sides give the data:

    * battery (DC) current: the motor's peak power from the empty, sagging pack, ``I = P_e / U``
      (:func:`peak_load`), at most the inverter's ``battery_current_peak`` (its DC input: fuse, contactor and
      capacitor ripple ratings);
    * phase current: the current the motor's peak torque takes (the motor's ``phase_current_peak``; torque is
      proportional to current below saturation) at most the inverter's ``phase_current_peak``.

    ``load``: the motor's :func:`peak_load` on ``pack``, if already computed.
    """
    if inverter is None:
        return []
    out = []
    load = load or peak_load(motor, pack)
    i_max = inverter.battery_current_peak
    if i_max is not None and math.isfinite(load.current) and load.current > i_max:
        out.append(Reason(BATTERY_CURRENT, lambda: f"the motor's {num(load.power / 1e3)} kW from the pack empty at "
                                                   f"{num(load.voltage)} V draws {num(load.current)} A, above the "
                                                   f"inverter {inverter.id}'s battery current {num(i_max)} A"))
    if motor.phase_current_peak is not None and inverter.phase_current_peak is not None \
            and motor.phase_current_peak > inverter.phase_current_peak:
        out.append(Reason(PHASE_CURRENT, lambda: f"the {_kind(motor)} {motor.id} takes "
                                                 f"{num(motor.phase_current_peak)} A for its peak torque "
                                                 f"{num(motor.peak_torque)} N*m, above the inverter {inverter.id}'s "
                                                 f"phase current {num(inverter.phase_current_peak)} A"))
    return out


def charger_reasons(pack: Pack, charger: Charger | None) -> list[Reason]:
    """The charger's DC window must hold the pack from empty (open circuit, ``S V_min``: charging starts at rest)
    to full (``S V_max``): below its minimum a charger cannot regulate (the Tesla Gen2 charger is destroyed much
    under 200 V DC, whatever its label says), above its maximum it cannot finish the charge."""
    if charger is None:
        return []
    short = []
    if pack.empty_voltage < charger.dc_voltage_min:
        short.append(f"empty {num(pack.empty_voltage)} V is below its {num(charger.dc_voltage_min)} V")
    if pack.full_voltage > charger.dc_voltage_max:
        short.append(f"full {num(pack.full_voltage)} V is above its {num(charger.dc_voltage_max)} V")
    if not short:
        return []
    return [Reason(CHARGER_WINDOW, f"the charger {charger.id} charges {num(charger.dc_voltage_min)} - "
                                   f"{num(charger.dc_voltage_max)} V; the pack {' and '.join(short)}")]


def parts_mass(combination: Combination) -> float:
    """Mass of the motor, inverter and charger [kg] (a part without a mass counts 0)."""
    parts = (combination.motor, combination.inverter, combination.charger)
    return sum((p.mass or 0.0) for p in parts if p is not None)


@dataclass(frozen=True)
class AxleLimits:
    """A vehicle's mass budget as the mass rule uses it [SI]: the laden vehicle without the budget's added parts
    and battery (``base_mass`` = donor - removed + occupants + cargo [kg], its ``base_moment`` about the front axle
    [kg*m]), where a combination's motor, inverter and charger go (``parts_position``: the centre of mass of the
    budget's added parts, which they replace) and its pack goes (``battery_position``) [m], the ``wheelbase`` [m]
    and the ratings ``gvwr``, ``gawr_front``, ``gawr_rear`` [kg]."""

    base_mass: float
    base_moment: float
    parts_position: float
    battery_position: float
    wheelbase: float
    gvwr: float
    gawr_front: float
    gawr_rear: float


def laden_loads(pack: Pack, combination: Combination, limits: AxleLimits) -> tuple:
    """``(mass, front, rear)`` of the laden vehicle with the combination [kg]: ``m = m_base + m_parts + m_pack``,
    ``M = M_base + m_parts x_parts + m_pack x_battery``, ``W_r = M / L``, ``W_f = m - W_r``."""
    parts = parts_mass(combination)
    mass = limits.base_mass + parts + pack.mass
    moment = limits.base_moment + parts * limits.parts_position + pack.mass * limits.battery_position
    front, rear = axle_loads(mass, moment, limits.wheelbase)
    return mass, float(front), float(rear)


def mass_reasons(pack: Pack, combination: Combination, limits: AxleLimits | None) -> list[Reason]:
    """The laden vehicle with the combination's pack and parts in place of the budget's battery and added parts
    (:func:`laden_loads`) at most its GVWR, and each axle's load at most its rating (GAWR), where the vehicle
    has a mass budget (``limits``; None: no rule). Above a rating the springs, axles, tyres and brakes carry more
    than they are made for (and the vehicle is not legal on the road)."""
    if limits is None:
        return []
    mass, front, rear = laden_loads(pack, combination, limits)
    over = [(what, load, rating_name, rating) for what, load, rating_name, rating in
            (("laden", mass, "GVWR", limits.gvwr), ("front axle", front, "GAWR front", limits.gawr_front),
             ("rear axle", rear, "GAWR rear", limits.gawr_rear)) if load > rating]
    if not over:
        return []
    return [Reason(MASS, lambda: f"with the pack {num(pack.mass)} kg and the motor, inverter and charger "
                                 f"{num(parts_mass(combination))} kg: " + "; ".join(
                                     f"{what} {num(load)} kg > {rating_name} {num(rating)} kg"
                                     for what, load, rating_name, rating in over))]


def drive_reasons(pack: Pack, motor: Motor, inverter: Inverter | None, load: Load | None = None) -> list[Reason]:
    """The reasons of the motor and inverter on ``pack``: pairing, then (if paired) the voltage windows at full and
    empty and the currents. An inverter that is not known to drive the motor is rejected for that alone: its
    windows and ratings are not checked (the motor's are). ``load``: the motor's :func:`peak_load` on ``pack``,
    if already computed (the same for every inverter)."""
    pairing = pairing_reasons(motor, inverter)
    if pairing:
        inverter = None
    load = load or peak_load(motor, pack)
    return (pairing + full_voltage_reasons(pack, motor, inverter) + empty_voltage_reasons(pack, motor, inverter, load)
            + current_reasons(pack, motor, inverter, load))


def rejections(combination: Combination, limits: AxleLimits | None = None,
               packaging_mass_fraction: float = 0.0, pack: Pack | None = None) -> tuple[Reason, ...]:
    """Every reason ``combination`` is rejected, in the order of :data:`CODES` (empty: compatible):
    :func:`drive_reasons`, :func:`charger_reasons`, :func:`mass_reasons`.

    Parameters
    ----------
    combination : Combination
    limits : AxleLimits, optional
        The vehicle's mass budget (:class:`AxleLimits`); None: no mass rule.
    packaging_mass_fraction : float
        The pack's enclosure, BMS and wiring as a fraction of the modules' mass [-].
    pack : Pack, optional
        The combination's pack, if already computed (:func:`pack_of`).
    """
    c = combination
    if pack is None:
        pack = pack_of(c.module, c.series, c.parallel, packaging_mass_fraction)
    return combine(drive_reasons(pack, c.motor, c.inverter), charger_reasons(pack, c.charger),
                   mass_reasons(pack, c, limits))


def combine(drive: list, charger: list, mass: list) -> tuple[Reason, ...]:
    """The reasons of the three groups in the order of :data:`CODES`."""
    return tuple(drive + charger + mass)


def pack_counts(module: Module, counts):
    """``counts`` for ``module``: an iterable of ints, or a callable taking the module and returning one."""
    return list(counts(module) if callable(counts) else counts)


def packs_of(catalogue: Catalogue, series, parallel) -> list:
    """The ``(module, series, parallel)`` packs of ``catalogue`` in the order :func:`enumerate_combinations`
    takes them (modules in catalogue order, then ``series`` x ``parallel``)."""
    return [(module, s, p) for module in catalogue.modules
            for s, p in product(pack_counts(module, series), pack_counts(module, parallel))]


def enumerate_combinations(catalogue: Catalogue, series, parallel, limits: AxleLimits | None = None,
                           packaging_mass_fraction: float = 0.0, packs: slice | None = None):
    """Every combination of ``catalogue`` with its reasons: yields ``(Combination, tuple of Reason)``.

    Motors (each with every inverter, or with none where its inverter is integrated or the catalogue has no
    inverter: ``pairing`` then says it needs one) x modules x ``series`` x
    ``parallel`` x chargers (or no charger where the catalogue has none). ``series`` and ``parallel`` are
    iterables of counts, or callables taking a module and returning them (a whole pack: ``[1]``). ``packs``,
    a slice of :func:`packs_of`, keeps only those packs (a contiguous share of the same sequence)."""
    chargers = catalogue.chargers or (None,)
    drives = [(m, i) for m in catalogue.motors
              for i in ((None,) if m.integrated else (catalogue.inverters or (None,)))]
    chosen = packs_of(catalogue, series, parallel)
    for module, s, p in (chosen if packs is None else chosen[packs]):
        pack = pack_of(module, s, p, packaging_mass_fraction)
        by_charger = [charger_reasons(pack, charger) for charger in chargers]
        loads = {id(m): peak_load(m, pack) for m in catalogue.motors}       # one per motor, not per inverter
        for motor, inverter in drives:
            drive = drive_reasons(pack, motor, inverter, loads[id(motor)])
            for charger, charging in zip(chargers, by_charger):
                c = Combination(motor, inverter, module, s, p, charger)
                yield c, combine(drive, charging, mass_reasons(pack, c, limits))


@dataclass(frozen=True)
class Tally:
    """Combinations evaluated, passing, rejected, and rejected by each reason (a combination with two reasons
    counts under both; ``only`` counts the combinations that reason alone rejects)."""

    evaluated: int
    passing: int
    by_reason: dict
    only: dict

    @property
    def rejected(self) -> int:
        return self.evaluated - self.passing


def count_rejections(results) -> Tally:
    """A :class:`Tally` of ``(combination, reasons)`` pairs (:func:`enumerate_combinations`)."""
    evaluated = passing = 0
    by_reason: dict = dict.fromkeys(CODES, 0)
    only: dict = dict.fromkeys(CODES, 0)
    for _, reasons in results:
        evaluated += 1
        if not reasons:
            passing += 1
            continue
        codes = {r.code for r in reasons}
        for code in codes:
            by_reason[code] += 1
        if len(codes) == 1:
            (single,) = codes
            only[single] += 1
    return Tally(evaluated, passing, {k: n for k, n in by_reason.items() if n}, {k: n for k, n in only.items() if n})


def merge_tallies(tallies) -> Tally:
    """One :class:`Tally` of the tallies of disjoint shares of the combinations (sums; keys in the order of
    :data:`CODES`, as :func:`count_rejections` gives them)."""
    tallies = list(tallies)
    by_reason: Counter = Counter()
    only: Counter = Counter()
    for t in tallies:
        by_reason.update(t.by_reason)
        only.update(t.only)
    order = list(CODES)
    return Tally(sum(t.evaluated for t in tallies), sum(t.passing for t in tallies),
                 {k: by_reason[k] for k in order if by_reason[k]}, {k: only[k] for k in order if only[k]})
