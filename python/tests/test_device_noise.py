"""The device build's noise-level rule for B (owc_py.device.bem.treat_damping, apply_noise_rule;
docs/DEVICES.md, "Damping at the noise level") on synthetic 4×4 rows: no Capytaine, milliseconds.

A row with every B_ii above its error estimate σ_ii and B positive semi-definite is written as
solved, bit for bit; a row whose B is PSD only within its error (sym(B) + diag σ ⪰ 0) comes out
PSD, each entry moved by at most |λ| √(σ_ii σ_jj) (λ the smallest eigenvalue of Σ^{-1/2} sym(B)
Σ^{-1/2}) and the resolved pairs' asymmetry kept; a row that is not PSD within its error is
refused and left as it was; the record's counts and the per-DOF data limits match."""
import math

import numpy as np
import pytest

from owc_py.device import bem

SURGE, HEAVE, PITCH, PISTON = range(4)


def resolved_row(rng, omega):
    """A PSD B with surge, heave, pitch well above their errors and a resolved piston, slightly
    asymmetric (a BEM's reciprocity error of 1 %)."""
    g = rng.normal(size=(4, 4)) * np.array([30.0, 10.0, 2.0, 5.0])[:, None]
    b = g @ g.T + np.diag([50.0, 20.0, 3.0, 8.0])
    asym = 0.01 * rng.normal(size=(4, 4)) * np.sqrt(np.outer(np.diag(b), np.diag(b)))
    return b + asym - asym.T, omega


def noisy_row(rng, piston_damping, coupling):
    """Resolved surge, heave, pitch; the piston's B at the noise level (``piston_damping``, N·s/m)
    with noise couplings to heave that are not reciprocal (B_hp ≠ B_ph)."""
    b, _ = resolved_row(rng, 0.0)
    b[PISTON, :] = b[:, PISTON] = 0.0
    b[PISTON, PISTON] = piston_damping
    b[HEAVE, PISTON] = coupling
    b[PISTON, HEAVE] = -0.5 * coupling
    return b


SIGMA = np.array([2.0, 1.0, 0.2, 0.5])  # σ_ii of each DOF's B_ii (surge, heave, pitch, piston)
FLOOR = 1e-6
SCALE = np.sqrt(np.outer([400.0, 100.0, 10.0, 10.0], [400.0, 100.0, 10.0, 10.0]))


def test_a_well_resolved_row_is_written_as_solved():
    rng = np.random.default_rng(1)
    b, _ = resolved_row(rng, 2.0)
    assert np.all(np.diag(b) > SIGMA)
    new, t = bem.treat_damping(b, SIGMA, SCALE, FLOOR, 2.0)
    assert t.action == "untouched" and t.noise_dofs == () and t.changed_entries == 0
    assert new.tobytes() == b.tobytes()


def test_a_row_psd_within_its_error_is_projected_and_changes_stay_within_it():
    rng = np.random.default_rng(2)
    b = noisy_row(rng, piston_damping=-0.2, coupling=0.3)
    sym = 0.5 * (b + b.T)
    w = 1.0 / np.sqrt(SIGMA)
    lam = np.linalg.eigvalsh(sym * np.outer(w, w)).min()
    assert -1.0 <= lam < 0.0  # not PSD, but within its error
    new, t = bem.treat_damping(b, SIGMA, SCALE, FLOOR, 7.0)
    assert t.action == "projected" and t.noise_dofs == ("piston",)
    assert math.isclose(t.smallest_eigenvalue, lam, rel_tol=1e-12)
    # PSD after (to rounding), and owc's reader accepts it
    new_sym = 0.5 * (new + new.T)
    assert np.linalg.eigvalsh(new_sym * np.outer(w, w)).min() >= -1e-12
    assert bem.damping_is_passive(bem.FrequencyResult(7.0, np.zeros((4, 4)), new, np.zeros((1, 4), complex),
                                                      np.zeros(1)), FLOOR)
    # each entry moved by at most |λ| √(σ_i σ_j) beyond half the asymmetry of a noise pair
    delta = np.abs(new - b)
    bound = abs(lam) * np.sqrt(np.outer(SIGMA, SIGMA)) + 0.5 * np.abs(b - b.T) * 1.000001
    assert np.all(delta <= bound + 1e-12)
    assert t.max_change_in_errors == pytest.approx(float(np.max(delta / np.sqrt(np.outer(SIGMA, SIGMA)))))
    assert t.changed_entries == int(np.count_nonzero(delta))
    # the piston's couplings are written symmetric; the resolved pairs keep their asymmetry
    assert np.allclose(new[PISTON, :], new[:, PISTON], rtol=0, atol=0)
    for i, j in [(SURGE, HEAVE), (SURGE, PITCH), (HEAVE, PITCH)]:
        assert new[i, j] - new[j, i] == pytest.approx(b[i, j] - b[j, i], abs=1e-9)


def test_a_psd_row_with_a_noise_dof_is_only_symmetrized():
    rng = np.random.default_rng(3)
    b = noisy_row(rng, piston_damping=0.3, coupling=0.05)  # B_pp below σ = 0.5 but B PSD
    new, t = bem.treat_damping(b, SIGMA, SCALE, FLOOR, 6.0)
    assert t.action == "symmetrized" and t.noise_dofs == ("piston",)
    assert t.changed_entries == 2  # B_hp and B_ph, to their mean
    assert new[HEAVE, PISTON] == new[PISTON, HEAVE] == pytest.approx(0.5 * (b[HEAVE, PISTON] + b[PISTON, HEAVE]))
    mask = np.ones((4, 4), bool)
    mask[HEAVE, PISTON] = mask[PISTON, HEAVE] = False
    assert np.array_equal(new[mask], b[mask])


def test_a_row_not_psd_within_its_error_is_refused_and_left_as_it_is():
    rng = np.random.default_rng(4)
    b = noisy_row(rng, piston_damping=-2.0, coupling=0.0)  # −2 N·s/m against σ = 0.5: an irregular frequency
    new, t = bem.treat_damping(b, SIGMA, SCALE, FLOOR, 10.5)
    assert t.action == "refused" and t.smallest_eigenvalue < -1.0
    assert new.tobytes() == b.tobytes() and t.changed_entries == 0


def test_the_rule_over_a_table_counts_rows_and_limits_the_noise_dof():
    """Eight rows: the piston's B peaks at 2 rad/s and is at the noise level from 6 rad/s; the rule
    examines five rows (their own errors), touches only the noisy ones and reports the limit."""
    rng = np.random.default_rng(5)
    omegas = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
    rows = []
    for w in omegas:
        b, _ = resolved_row(rng, w)
        if w >= 6.0:
            b = noisy_row(rng, piston_damping={6.0: 0.3, 7.0: -0.2, 8.0: -5.0}[w], coupling=0.3)
        else:
            b[PISTON, PISTON] += 40.0 if w == 2.0 else 0.0
        rows.append(bem.FrequencyResult(w, np.eye(4), b, np.ones((1, 4), complex), np.zeros(1)))
    examined = [2.0, 5.0, 6.0, 7.0, 8.0]
    errors = [{"radiation_damping": np.diag(SIGMA)} for _ in examined]
    conv = bem.Convergence([0.1, 0.14, 0.2], [400, 200, 100], examined, errors, errors, [], 0, 0)
    s = {"radiation_damping": SCALE}
    out, rule = bem.apply_noise_rule(rows, conv, s)
    actions = {t.omega_rad_s: t.action for t in rule.treatments}
    assert actions == {2.0: "untouched", 5.0: "untouched", 6.0: "symmetrized", 7.0: "projected", 8.0: "refused"}
    assert (rule.count("untouched"), rule.count("symmetrized"), rule.count("projected"), rule.count("refused")) == (2, 1, 1, 1)
    assert rule.limits == {"piston": 6.0}
    for r, o in zip(rows, out):  # rows not examined, untouched or refused are the solve's, bit for bit
        if actions.get(r.omega_rad_s, "untouched") in ("untouched", "refused"):
            assert o.radiation_damping.tobytes() == r.radiation_damping.tobytes()
        else:
            assert not np.array_equal(o.radiation_damping, r.radiation_damping)


def test_bad_error_estimates_are_refused():
    b = np.eye(4)
    with pytest.raises(ValueError, match="sigma"):
        bem.treat_damping(b, np.ones(3), SCALE, FLOOR)
    with pytest.raises(ValueError, match="floor"):
        bem.treat_damping(b, np.ones(4), SCALE, 0.0)
    with pytest.raises(ValueError, match="sigma"):
        bem.treat_damping(b, np.array([1.0, np.nan, 1.0, 1.0]), SCALE, FLOOR)


def test_the_extension_stops_below_a_defect_owcs_reader_finds():
    """A table whose added mass has a spike above the band (what owc's hygiene stage calls an
    irregular frequency, or a defect like one, and a case's reader refuses by default): the
    build keeps the rows below it (docs/DEVICES.md, "Frequencies"); a spike in the band stays,
    for the case's reader to name. The spike is found by owc's own detector through
    ``HydroDatabase.irregular_frequencies``, on the table text the build writes."""
    import owc_py
    from owc_py.device import build as device_build

    omegas = [float(w) for w in np.linspace(0.5, 4.0, 15)]

    def table(spike_at):
        lines = ["# owc hydrodynamic table, format 1", "quantity,omega_rad_s,dof_i,dof_j,real,imag"]
        dofs = ("surge", "heave", "pitch", "piston")
        for w in omegas:
            for k, d in enumerate(dofs):
                a = 100.0 * (k + 1) * (1.0 + 0.1 * w)
                if d == "heave" and abs(w - spike_at) < 1e-9:
                    a *= 1.3
                b = (k + 1) * w * math.exp(-w)
                for e in dofs:
                    lines.append(f"added_mass,{w!r},{d},{e},{a if e == d else 0.0!r},0.0")
                    lines.append(f"radiation_damping,{w!r},{d},{e},{b if e == d else 0.0!r},0.0")
                lines.append(f"excitation,{w!r},{d},,{(k + 1) * math.exp(-w)!r},0.0")
        for k, d in enumerate(dofs[1:]):
            lines.append(f"hydrostatic_stiffness,,{d},{d},{1000.0 * (k + 1)!r},0.0")
        return "\n".join(lines) + "\n"

    results = [bem.FrequencyResult(float(w), np.eye(4), np.eye(4), np.ones((1, 4), complex), np.zeros(1))
               for w in omegas]
    spike = float(omegas[11])  # 3.25 rad/s, above a band that ends at 2.5 rad/s
    database = owc_py.HydroDatabase.from_table_string(table(spike), symmetry_tolerance=0.05)
    found = database.irregular_frequencies(0.05)
    assert [w for w, _ in found] == [spike], found
    assert "added_mass" in found[0][1] or "A(heave, heave)" in found[0][1], found
    kept, (omega, evidence) = device_build.stop_below_defects(results, found, band_top_rad_s=2.5)
    assert omega == spike and [r.omega_rad_s for r in kept] == [float(w) for w in omegas if w < spike]
    # In the band: left for the case's reader.
    assert device_build.stop_below_defects(results, found, band_top_rad_s=3.5) is None
    # A smooth table has none.
    assert owc_py.HydroDatabase.from_table_string(table(-1.0), symmetry_tolerance=0.05).irregular_frequencies(0.05) == []
    with pytest.raises(ValueError, match="definiteness_tolerance"):
        database.irregular_frequencies(-1.0)
