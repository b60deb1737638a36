"""Compatibility rules (evbook.model.compatibility) on a hand-made catalogue whose every combination is worked out
by hand below, each rejection reason on a case that triggers it and only it, and a few facts of the shipped parts.

The hand-made catalogue (HAND, written to tmp_path as a team file and loaded alone):

    modules  mod-a  8 - 12 V (empty - full), 20 mohm, 10 kg        mod-b  40 - 50 V, no resistance given, 20 kg
    motors   du     drive unit, inverter integrated, 160 - 380 V, 60 kW (no efficiency: 60 kW at the battery), 90 kg
             ma     motor, runs with inv-a, 180 - 420 V, 40 kW at efficiency 0.8 = 50 kW at the battery,
                    400 A phase current at its peak torque, 50 kg
             mb     motor, no inverter listed, 100 - 300 V, 15 kW (15 kW at the battery), 40 kg
    inverters inv-a drives [ma], 190 - 390 V, battery current 240 A, phase current 450 A, 10 kg
             inv-b  drives any, 160 - 350 V, phase current 300 A (no battery rating), 5 kg
    chargers ch-a   190 - 410 V, 10 kg                               ch-b   210 - 450 V, 8 kg

Packs enumerated (S x module voltage; R = S x 20 mohm / P; matched-load maximum V_empty^2 / 4R):

    P1 mod-a 25s1p  full 25 x 12 = 300 V, empty 25 x 8 = 200 V, R = 0.5 ohm,   max 200^2 / 2   = 20 kW
    P2 mod-a 25s4p  full 300 V,           empty 200 V,          R = 0.125 ohm, max 200^2 / 0.5 = 80 kW
    P3 mod-b 5s1p   full 5 x 50 = 250 V,  empty 5 x 40 = 200 V, R = 0
    P4 mod-b 8s1p   full 8 x 50 = 400 V,  empty 8 x 40 = 320 V, R = 0

Peak load on the empty pack, I = 2P / (V + sqrt(V^2 - 4RP)), U = V - I R:

    P1  du 60 kW > 20 kW and ma 50 kW > 20 kW: the pack cannot deliver them (pack-power; U taken as 200 V, open
        circuit). mb: sqrt(200^2 - 4 x 0.5 x 15000) = sqrt(10000) = 100, I = 30000 / 300 = 100 A, U = 200 - 50 = 150 V
    P2  du: sqrt(40000 - 30000) = 100, I = 120000 / 300 = 400 A, U = 200 - 400 x 0.125 = 150 V
        ma: sqrt(40000 - 25000) = 122.47, I = 100000 / 322.47 = 310.1 A, U = 200 - 38.8 = 161.2 V
        mb: sqrt(40000 - 7500) = 180.28, I = 30000 / 380.28 = 78.9 A, U = 200 - 9.9 = 190.1 V
    P3  no sag: U = 200 V; du 60000 / 200 = 300 A, ma 250 A, mb 75 A
    P4  no sag: U = 320 V; du 187.5 A, ma 156.25 A, mb 46.9 A

Drives: du (alone), ma + inv-a, ma + inv-b (any), mb + inv-a (pairing: inv-a drives only ma, mb lists none),
mb + inv-b (any). ma + inv-b always has phase-current (400 A > 300 A); ma + inv-a does not (400 <= 450 A).

    pack  du              ma + inv-a                  ma + inv-b                mb + inv-a          mb + inv-b
    P1    pack-power      pack-power                  pack-power, phase         pairing             under-inv (150<160)
    P2    under-motor     under-inv (161.2<190),      under-motor (161.2<180),  pairing             -
          (150<160)       under-motor (<180),         phase
                          battery (310.1>240)
    P3    -               battery (250>240)           phase                     pairing             -
    P4    full-motor      full-inv (400>390)          full-inv (400>350),       pairing, full-motor full-inv (400>350),
          (400>380)                                   phase                     (400>300)           full-motor (400>300)

(Limits are inclusive: P1 mb is at its 300 V maximum full, P3 du at 200 V >= 160 V.) Chargers: ch-a (190 - 410 V)
holds every pack (200 - 400 V); ch-b (210 - 450 V) rejects P1, P2, P3 (empty 200 V < 210 V) and holds P4.

So 4 packs x 5 drives x 2 chargers = 40 combinations; passing: P2 mb + inv-b, P3 du, P3 mb + inv-b, all with ch-a (3).
Rejections by reason (drive reasons twice, once per charger): pairing 4 x 2 = 8, full-over-inverter 3 x 2 = 6,
full-over-motor 3 x 2 = 6, pack-power 3 x 2 = 6, empty-under-inverter 2 x 2 = 4, empty-under-motor 3 x 2 = 6,
battery-current 2 x 2 = 4, phase-current 4 x 2 = 8, charger-window 3 packs x 5 drives = 15. Alone: with ch-a the
single-reason cells of the table (pairing 3, pack-power 2, under-inv 1, under-motor 1, battery 1, phase 1,
full-motor 1, full-inv 1); with ch-b the three passing drives of P2, P3 (charger-window 3) and P4's du and
ma + inv-a (full-motor 1, full-inv 1).
"""

from __future__ import annotations

import math

import pytest
import yaml

from evbook.io.catalogue import Charger, DriveUnit, Inverter, Module, Motor, load_catalogue
from evbook.model import compatibility as cm
from evbook.model.compatibility import Combination, count_rejections, enumerate_combinations, rejections

pytestmark = pytest.mark.filterwarnings("error")

HAND = """\
- {id: du, name: drive unit, kind: drive_unit, inverter: integrated, peak_torque: "200 N*m", peak_power: "60 kW",
   max_speed: "10000 rpm", gear_ratio: "9", voltage_min: "160 V", voltage_max: "380 V", mass: "90 kg"}
- {id: ma, name: motor a, kind: motor, inverter: [inv-a], peak_torque: "150 N*m", peak_power: "40 kW",
   efficiency: "0.8", max_speed: "8000 rpm", voltage_min: "180 V", voltage_max: "420 V", phase_current_peak: "400 A",
   mass: "50 kg"}
- {id: mb, name: motor b, kind: motor, inverter: [], peak_torque: "60 N*m", peak_power: "15 kW",
   max_speed: "6000 rpm", voltage_min: "100 V", voltage_max: "300 V", mass: "40 kg"}
- {id: inv-a, name: inverter a, kind: inverter, drives: [ma], voltage_min: "190 V", voltage_max: "390 V",
   battery_current_peak: "240 A", phase_current_peak: "450 A", mass: "10 kg"}
- {id: inv-b, name: inverter b, kind: inverter, drives: any, voltage_min: "160 V", voltage_max: "350 V",
   phase_current_peak: "300 A", mass: "5 kg"}
- {id: mod-a, name: module a, kind: module, nominal_voltage: "10 V", max_voltage: "12 V", min_voltage: "8 V",
   capacity: "100 A*h", mass: "10 kg", internal_resistance: "20 mohm"}
- {id: mod-b, name: module b, kind: module, nominal_voltage: "45 V", max_voltage: "50 V", min_voltage: "40 V",
   capacity: "50 A*h", mass: "20 kg"}
- {id: ch-a, name: charger a, kind: charger, power: "6 kW", dc_voltage_min: "190 V", dc_voltage_max: "410 V",
   mass: "10 kg"}
- {id: ch-b, name: charger b, kind: charger, power: "3 kW", dc_voltage_min: "210 V", dc_voltage_max: "450 V",
   mass: "8 kg"}
"""
META = {"id", "name", "kind", "inverter", "drives"}
SERIES = {"mod-a": [25], "mod-b": [5, 8]}
PARALLEL = {"mod-a": [1, 4], "mod-b": [1]}


def sourced(text: str) -> str:
    """The catalogue text with every value cited as an assumption (the loader requires a source per value)."""
    parts = yaml.safe_load(text)
    for p in parts:
        p["sources"] = {k: {"kind": "assumption", "reason": "hand-made test part"} for k in p if k not in META}
    return yaml.safe_dump(parts, sort_keys=False)


@pytest.fixture
def hand(tmp_path):
    def load(text=HAND):
        d = tmp_path / "hand"
        d.mkdir(exist_ok=True)
        (d / "hand.yaml").write_text(sourced(text), encoding="utf-8")
        return load_catalogue([d], shipped=False)
    return load


def combo(c, motor, inverter, module, s, p, charger="ch-a"):
    return Combination(c.part(motor), c.part(inverter) if inverter else None, c.part(module), s, p,
                       c.part(charger) if charger else None)


def codes(reasons):
    return [r.code for r in reasons]


def run(c, **kw):
    return list(enumerate_combinations(c, lambda m: SERIES[m.id], lambda m: PARALLEL[m.id], **kw))


# --- the whole hand-made catalogue -----------------------------------------------------------------------------------

def test_the_hand_made_catalogue_passes_and_rejects_as_worked_out(hand):
    c = hand()
    assert [type(p) for p in c.parts[:3]] == [DriveUnit, Motor, Motor]
    results = run(c)
    passing = sorted((x.motor.id, x.inverter.id if x.inverter else None, x.module.id, x.series, x.parallel,
                      x.charger.id) for x, reasons in results if not reasons)
    assert passing == [("du", None, "mod-b", 5, 1, "ch-a"), ("mb", "inv-b", "mod-a", 25, 4, "ch-a"),
                       ("mb", "inv-b", "mod-b", 5, 1, "ch-a")]
    tally = count_rejections(results)
    assert (tally.evaluated, tally.passing, tally.rejected) == (40, 3, 37)
    assert tally.by_reason == {"pairing": 8, "full-over-inverter": 6, "full-over-motor": 6, "pack-power": 6,
                               "empty-under-inverter": 4, "empty-under-motor": 6, "battery-current": 4,
                               "phase-current": 8, "charger-window": 15}
    assert tally.only == {"pairing": 3, "full-over-inverter": 2, "full-over-motor": 2, "pack-power": 2,
                          "empty-under-inverter": 1, "empty-under-motor": 1, "battery-current": 1,
                          "phase-current": 1, "charger-window": 3}
    table = {(x.motor.id, x.inverter.id if x.inverter else None, x.module.id, x.series, x.parallel): codes(r)
             for x, r in results if x.charger.id == "ch-a"}
    assert table[("ma", "inv-a", "mod-a", 25, 4)] == ["empty-under-inverter", "empty-under-motor", "battery-current"]
    assert table[("ma", "inv-b", "mod-a", 25, 1)] == ["pack-power", "phase-current"]
    assert table[("mb", "inv-a", "mod-b", 8, 1)] == ["pairing", "full-over-motor"]
    assert table[("mb", "inv-b", "mod-b", 8, 1)] == ["full-over-inverter", "full-over-motor"]
    for x, r in results:                         # the enumeration's reasons are those of the one-combination rule
        assert rejections(x) == r


# --- each reason on a case that triggers it and only it ----------------------------------------------------------

#: (code, combination: motor, inverter, module, S, P, charger; words of the sentence, numbers worked out above)
ALONE = [
    ("pairing", ("mb", "inv-a", "mod-b", 5, 1, "ch-a"),
     ["inverter inv-a is not known to drive the motor mb", "runs with: none", "drives: ma"]),
    ("full-over-inverter", ("ma", "inv-a", "mod-b", 8, 1, "ch-a"),
     ["8 x 50 V = 400 V, is above the inverter inv-a's maximum 390 V"]),
    ("full-over-motor", ("du", None, "mod-b", 8, 1, "ch-a"),
     ["8 x 50 V = 400 V, is above the drive unit du's maximum 380 V"]),
    ("pack-power", ("du", None, "mod-a", 25, 1, "ch-a"),
     ["cannot deliver the motor's 60 kW", "at most 200 V^2 / (4 x 0.5 ohm) = 20 kW"]),
    ("empty-under-inverter", ("mb", "inv-b", "mod-a", 25, 1, "ch-a"),
     ["25 x 8 V - 100 A x 0.5 ohm = 150 V, is below the inverter inv-b's minimum 160 V"]),
    ("empty-under-motor", ("du", None, "mod-a", 25, 4, "ch-a"),
     ["25 x 8 V - 400 A x 0.125 ohm = 150 V, is below the drive unit du's minimum 160 V"]),
    ("battery-current", ("ma", "inv-a", "mod-b", 5, 1, "ch-a"),
     ["motor's 50 kW from the pack empty at 200 V draws 250 A, above the inverter inv-a's battery current 240 A"]),
    ("phase-current", ("ma", "inv-b", "mod-b", 5, 1, "ch-a"),
     ["motor ma takes 400 A for its peak torque 150 N*m, above the inverter inv-b's phase current 300 A"]),
    ("charger-window", ("du", None, "mod-b", 5, 1, "ch-b"),
     ["charger ch-b charges 210 - 450 V; the pack empty 200 V is below its 210 V"]),
]


@pytest.mark.parametrize("code, parts, words", ALONE, ids=[a[0] for a in ALONE])
def test_each_reason_alone(hand, code, parts, words):
    reasons = rejections(combo(hand(), *parts))
    assert codes(reasons) == [code]
    for w in words:
        assert w in reasons[0].message, reasons[0].message
    assert code in cm.CODES


#: A hand-made mass budget: the base (donor - removed + occupants + cargo) 1000 kg with its centre of mass 1.25 m
#: behind the front axle (moment 1250 kg*m), the parts at 0.5 m, the pack at 2.0 m, wheelbase 2.5 m. A combination of
#: parts m_p and pack m_b: m = 1000 + m_p + m_b, M = 1250 + 0.5 m_p + 2 m_b, rear = M / 2.5 = 500 + 0.2 m_p + 0.8 m_b,
#: front = m - rear = 500 + 0.8 m_p + 0.2 m_b.
def limits(gvwr=1200.0, front=600.0, rear=600.0):
    return cm.AxleLimits(base_mass=1000.0, base_moment=1250.0, parts_position=0.5, battery_position=2.0,
                         wheelbase=2.5, gvwr=gvwr, gawr_front=front, gawr_rear=rear)


def test_the_mass_rule_against_the_gvwr_and_each_axle(hand):
    """du + 5 x mod-b + ch-a: pack 5 x 20 kg = 100 kg, parts 90 + 10 kg = 100 kg: laden 1200 kg, rear 500 + 20 + 80
    = 600 kg, front 500 + 80 + 20 = 600 kg: at every rating (inclusive); one kilogram under a rating, that rating
    alone. With 10 % packaging the pack is 110 kg: 1210 kg, rear 608 kg, front 602 kg."""
    c = hand()
    x = combo(c, "du", None, "mod-b", 5, 1)
    assert rejections(x) == () and rejections(x, limits()) == ()
    for kw, words in (({"gvwr": 1199.0}, "laden 1200 kg > GVWR 1199 kg"),
                      ({"front": 599.0}, "front axle 600 kg > GAWR front 599 kg"),
                      ({"rear": 599.0}, "rear axle 600 kg > GAWR rear 599 kg")):
        reasons = rejections(x, limits(**kw))
        assert codes(reasons) == ["mass"]
        assert reasons[0].message == ("with the pack 100 kg and the motor, inverter and charger 100 kg: " + words)
    reasons = rejections(x, limits(), packaging_mass_fraction=0.1)
    assert reasons[0].message.endswith("laden 1210 kg > GVWR 1200 kg; front axle 602 kg > GAWR front 600 kg; "
                                       "rear axle 608 kg > GAWR rear 600 kg")
    assert cm.laden_loads(cm.pack_of(x.module, 5, 1), x, limits()) == (1200.0, 600.0, 600.0)


def test_the_mass_rule_over_the_hand_made_catalogue(hand):
    """At GVWR 1200 kg a combination passes the mass rule iff parts + pack <= 200 kg (the axle ratings of 600 kg
    then hold too: rear 0.2 m_p + 0.8 m_b <= 100 and front 0.8 m_p + 0.2 m_b <= 100 for P3's 100 kg pack and at
    most 100 kg of parts). P1 (250 kg), P2 (1000 kg) and P4 (160 kg, parts at least 45 + 8 kg) fail: 30
    combinations; every P3 one holds (du + ch-a exactly 200 kg). Passing then: P3 du + ch-a and P3 mb + inv-b +
    ch-a (P2 mb + inv-b + ch-a, 1045 kg of pack and parts, is out)."""
    tally = count_rejections(run(hand(), limits=limits()))
    assert tally.by_reason["mass"] == 30 and tally.passing == 2
    assert tally.only["mass"] == 1                        # P2 mb + inv-b + ch-a: its only reason


def test_limits_are_inclusive_and_a_rating_moved_moves_the_verdict(hand):
    """At inv-a's battery rating raised to 250 A, ma + inv-a on P3 (250 A) passes; at 249 A it does not."""
    assert rejections(combo(hand(HAND.replace('"240 A"', '"250 A"')), "ma", "inv-a", "mod-b", 5, 1)) == ()
    assert codes(rejections(combo(hand(HAND.replace('"240 A"', '"249 A"')), "ma", "inv-a", "mod-b", 5, 1))) \
        == ["battery-current"]


def test_pairing_of_integrated_units_and_bare_motors(hand):
    c = hand()
    assert codes(cm.pairing_reasons(c.part("du"), c.part("inv-b"))) == ["pairing"]
    assert "has its inverter integrated" in cm.pairing_reasons(c.part("du"), c.part("inv-b"))[0].message
    assert "needs an inverter" in cm.pairing_reasons(c.part("ma"), None)[0].message
    assert cm.pairing_reasons(c.part("du"), None) == [] and cm.pairing_reasons(c.part("ma"), c.part("inv-a")) == []


def test_a_charger_whose_maximum_is_below_the_full_pack(hand):
    c = hand()
    pack = cm.pack_of(c.part("mod-b"), 9, 1)                      # 9 x 40 = 360 V empty, 9 x 50 = 450 V full
    (reason,) = cm.charger_reasons(pack, c.part("ch-a"))
    assert reason.message.endswith("the pack full 450 V is above its 410 V")
    assert cm.charger_reasons(pack, c.part("ch-b")) == [] and cm.charger_reasons(pack, None) == []


def test_the_load_and_the_pack_are_the_closed_forms(hand):
    c = hand()
    pack = cm.pack_of(c.part("mod-a"), 25, 4, packaging_mass_fraction=0.15)
    assert (pack.full_voltage, pack.empty_voltage) == (300.0, 200.0)
    assert pack.resistance == pytest.approx(0.125) and pack.mass == pytest.approx(100 * 10 * 1.15)
    load = cm.peak_load(c.part("ma"), pack)
    assert load.power == pytest.approx(50e3)
    assert load.current == pytest.approx(100e3 / (200 + math.sqrt(15000)), rel=1e-12)
    assert load.voltage * load.current == pytest.approx(load.power, rel=1e-12)      # P = U I
    assert math.isnan(cm.peak_load(c.part("du"), cm.pack_of(c.part("mod-a"), 25, 1)).current)
    no_r = cm.empty_voltage_reasons(cm.pack_of(c.part("mod-b"), 3, 1), c.part("du"), None)
    assert codes(no_r) == ["empty-under-motor"] and "3 x 40 V (no resistance given) = 120 V" in no_r[0].message


# --- the shipped parts ------------------------------------------------------------------------------------------------

def test_shipped_parts_reproduce_what_converters_report():
    c = load_catalogue()
    ldu, gen2 = c.part("tesla-ldu", DriveUnit), c.part("tesla-gen2-charger", Charger)
    tesla = c.part("tesla-model-s-5.3", Module)
    # the Model S 85 pack, 16 modules in series: full 16 x 25.2 = 403.2 V <= 404 V; empty 16 x 16.8 = 268.8 V,
    # R = 16 x 3.6 mohm = 57.6 mohm, at most 268.8^2 / (4 x 0.0576) = 313.6 kW, less than 335 kW / 0.9 = 372.2 kW
    reasons = rejections(Combination(ldu, None, tesla, 16, 1, gen2))
    assert codes(reasons) == ["pack-power"] and "= 313.6 kW" in reasons[0].message
    # the Hyper9 HV is rated to 180 V DC: a 12-module Tesla pack (302.4 V full) is too much for it
    hyper9, bamocar = c.part("netgain-hyper9-hv", Motor), c.part("bamocar-d3-700-400", Inverter)
    reasons = rejections(Combination(hyper9, bamocar, tesla, 12, 1, gen2))
    assert codes(reasons) == ["full-over-motor"] and "302.4 V" in reasons[0].message and "180 V" in reasons[0].message
    # the Tesla Gen2 charger fails below 200 V DC: a 7s2p pack (7 x 16.8 = 117.6 V empty) is outside it; the
    # Hyper9's 120 hp / 0.9 = 99.4 kW sags it by I R = 940 A x 7 x 3.6 mohm / 2 = 11.8 V to 105.7 V, above its 100 V
    reasons = rejections(Combination(hyper9, bamocar, tesla, 7, 2, gen2))
    assert codes(reasons) == ["charger-window"] and "empty 117.6 V is below its 200 V" in reasons[0].message


def test_the_shipped_catalogue_enumerates_every_combination_once():
    c = load_catalogue()
    results = list(enumerate_combinations(c, range(1, 11), [1, 2]))
    integrated = sum(m.integrated for m in c.motors)
    drives = integrated + (len(c.motors) - integrated) * len(c.inverters)
    assert len(results) == len(c.modules) * 10 * 2 * drives * len(c.chargers)
    keys = {(x.motor.id, x.inverter and x.inverter.id, x.module.id, x.series, x.parallel, x.charger.id)
            for x, _ in results}
    assert len(keys) == len(results)


def test_a_catalogue_without_inverters_rejects_its_bare_motors_for_pairing(hand):
    text = "\n".join(line for line in HAND.replace("\n   ", " ").splitlines() if "kind: inverter" not in line)
    c = hand(text.replace("[inv-a]", "[]").replace("drives: [ma], ", ""))
    assert not c.inverters
    results = list(enumerate_combinations(c, [5], [1]))
    # du alone, ma and mb without an inverter, on 2 modules x 2 chargers
    assert len(results) == 3 * 2 * 2
    assert {codes(r)[0] for x, r in results if x.motor.id != "du"} == {"pairing"}
    assert all("needs an inverter" in r[0].message for x, r in results if x.motor.id != "du")


def test_a_reason_written_when_read_is_the_reason_written_at_once():
    """A sentence given as a function is written once, on first read, and the Reason then equals, hashes and
    pickles as the one given the sentence itself."""
    import pickle

    from evbook.model.compatibility import Reason

    calls = []

    def write():
        calls.append(1)
        return "the pack full, 96 x 4.2 V = 403.2 V, is above the inverter X's maximum 400 V"

    lazy = Reason("full-over-inverter", write)
    assert calls == []
    eager = Reason("full-over-inverter", write())
    assert lazy == eager and hash(lazy) == hash(eager) and lazy.message == eager.message
    assert len(calls) == 2                  # eager's call above, then lazy's first read only
    assert lazy.message.startswith("the pack full") and len(calls) == 2
    again = pickle.loads(pickle.dumps(Reason("pairing", lambda: "needs an inverter")))
    assert again == Reason("pairing", "needs an inverter") and again != Reason("mass", "needs an inverter")
