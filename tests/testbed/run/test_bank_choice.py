"""The scenario's bank choice: inline generators get a well-conditioned matching when one exists."""

from __future__ import annotations

import json
from pathlib import Path

from fdi.model.conditioning import singular_edges, uses_singular_edge
from testbed.config import bank_file, scenario_from_text
from testbed.run.unit import resolve_bank

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"
SHIPPED = json.loads((ROOT / "fdi" / "models" / "fixed_wing_uav.bank.json").read_text())

# GPS altitude against the east position integrated from the body velocities: only c105 solved
# for z (singular at the home longitude) closes it (the previous bank's r_s12_42)
GPS_EAST = (
    "c105 c110 c112 c113 c117 c118 c120 c121 c125 c129 c17 c2 c45 c46 c47 c49 c55 c58 c66 c67 c68 "
    "c70 c71 c80 d_pe d_u d_v d_w s1 s11 s12 s16 s17 s18 s19 s3 s4 s5 s6 s7 s8 s9"
).split()


def test_inline_generators_prefer_well_conditioned_matchings() -> None:
    from fdi.model import load_model

    model = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    prop = next(g for g in SHIPPED["generators"] if g["name"] == "r_s22_18")
    text = (
        (SCENARIOS / "prop_blade.yaml")
        .read_text()
        .replace(
            "bank: selected",
            "bank: [r_s22_18, {mso: " + json.dumps(prop["mso"]) + ", residual: s22, name: mine}, "
            "{mso: " + json.dumps(GPS_EAST) + ", residual: s12, name: gps_east}]",
        )
    )
    scenario = scenario_from_text(text, source="inline.yaml", base=SCENARIOS)
    names, gens, source = resolve_bank(scenario.fdi.bank, model, bank_file(scenario.model))
    assert names == ["r_s22_18", "mine", "gps_east"]
    edges = singular_edges(model)
    assert gens[0].matching == gens[1].matching and not uses_singular_edge(dict(gens[1].matching), edges)
    # the user asked for a set that needs a singular edge: it is built, and the source says so
    assert [(e.equation, e.variable) for e in uses_singular_edge(dict(gens[2].matching), edges)] == [
        ("c105", "z")
    ]
    assert "singular var_s edges used: c105->z" in source
