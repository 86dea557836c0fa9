"""The examples' physics: a geometry sweep through the built-in section solver; the orifice area
with the largest annual energy."""
import importlib.util
import math

import numpy as np

from conftest import ROOT


def load_example(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_deeper_walls_lower_the_water_column_resonance():
    example = load_example("sweep_geometry")
    drafts_m = [0.10, 0.20, 0.30]
    results = example.sweep(drafts_m, np.linspace(2.5, 8.0, 45))
    natural = [omega_n for _, _, _, omega_n in results]
    # The column inside the chamber alone (mass ρ S l on stiffness ρ g S) would resonate at
    # √(g/l); the water moved under the walls and outside only adds mass, so ω_n lies below it,
    # and a longer column resonates lower.
    for draft_m, omega_n in zip(drafts_m, natural):
        assert math.isfinite(omega_n), f"draft {draft_m}: no resonance between 2.5 and 8 rad/s"
        assert omega_n < math.sqrt(9.81 / draft_m), (draft_m, omega_n)
    assert natural[0] > natural[1] > natural[2], natural
    for draft_m, _, fd, _ in results:
        cwr = np.asarray(fd["capture_width_ratio"])
        sdof = np.asarray(fd["model"]) == "sdof"
        assert np.all(cwr <= 1.0), f"draft {draft_m}: a 2D device absorbs at most the incident power"
        # A symmetric 2D absorber with one mode (the piston of the fixed hull) radiates equally
        # both ways and absorbs at most half (Evans 1976). The section solver's energy identity
        # holds to 1e-3, hence the margin.
        assert np.all(cwr[sdof] <= 0.5 * 1.005), (draft_m, cwr[sdof].max())
        # The shipped turbine is close to matched: the peak comes near the bound.
        assert cwr[sdof].max() > 0.45, (draft_m, cwr[sdof].max())


def test_orifice_sweep_picks_the_interior_maximum_of_the_aep():
    example = load_example("orifice_aep_sweep")
    results = example.sweep()
    areas = [a for a, _ in results]
    assert areas == sorted(areas)
    scatter = {}
    for line in example.SCATTER.read_text().splitlines():
        if line and not line.startswith("#") and not line.startswith("hm0_m"):
            hm0, te, occurrence = (float(x) for x in line.split(","))
            scatter[(hm0, te)] = occurrence
    for model in ("sdof", "mdof"):
        aep = np.array([r["aep_kwh"][model] for _, r in results])
        best = int(np.argmax(aep))
        # Too small an orifice is nearly closed, too big nearly open: little power at both ends,
        # one maximum in between, rising to it and falling after it.
        assert 0 < best < len(aep) - 1, (model, aep)
        assert np.all(np.diff(aep[: best + 1]) > 0) and np.all(np.diff(aep[best:]) < 0), (model, aep)
        assert aep[0] < 0.5 * aep[best] and aep[-1] < 0.5 * aep[best], (model, aep)
        assert example.best_area(results, model) == (areas[best], aep[best])
        # The AEP is 8766 h × Σ P̄ × occurrence over the scatter file, read here on its own.
        for (_, r), expected in zip(results, aep):
            pm = r["power_matrix"]
            power = {(h, t): p for m, h, t, p in zip(pm["model"], pm["hm0_m"], pm["te_s"], pm["mean_power_w"]) if m == model}
            assert math.isclose(8.766 * sum(power[b] * f for b, f in scatter.items()), expected, rel_tol=1e-12)
        # A larger orifice: a larger equivalent conductance, a lower chamber pressure, more flow —
        # in every bin (G σ_Q(G) rises with G; |p̂| falls and |Q̂| = G|p̂| rises with G).
        per_area = []
        for _, r in results:
            pm = r["power_matrix"]
            rows = np.asarray(pm["model"]) == model
            per_area.append({k: np.asarray(pm[k])[rows] for k in ("conductance_m3_s_pa", "pressure_std_pa", "flux_std_m3_s", "capture_width_ratio")})
        for smaller, larger in zip(per_area, per_area[1:]):
            assert np.all(larger["conductance_m3_s_pa"] > smaller["conductance_m3_s_pa"])
            assert np.all(larger["pressure_std_pa"] < smaller["pressure_std_pa"])
            assert np.all(larger["flux_std_m3_s"] > smaller["flux_std_m3_s"])
        cwr = np.concatenate([a["capture_width_ratio"] for a in per_area])
        # The fixed symmetric hull absorbs at most half the incident power in every bin (Evans
        # 1976, frequency by frequency, so also over a spectrum); the section solver's energy
        # identity holds to 1e-3, hence the margin. No 2D device absorbs more than all of it.
        assert np.all(cwr <= (0.5 * 1.005 if model == "sdof" else 1.0)), (model, cwr.max())
