"""The examples' physics: a geometry sweep through the built-in section solver."""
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
