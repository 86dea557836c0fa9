"""The BEM readers from Python go through the same hygiene stage and piston conventions as a case
(docs/HYDRO_FORMATS.md, "Hygiene" and "Piston conventions"; docs/PYTHON.md): `piston_mode`,
`lid_centre_x`, `frequency_range`, `irregular_frequencies`, `repair`, and the Capytaine NetCDF and
BEMIO .h5 readers `read_capytaine` and `read_bemio`.
"""
import numpy as np
import pytest

import owc_py
from conftest import ROOT

LAB_BUOY = ROOT / "cases" / "lab_buoy_hydro.csv"
FIXTURES = ROOT / "tests" / "fixtures" / "bem"
WAMIT_MODES = {"surge": 1, "heave": 3, "pitch": 5, "piston": 7}
CAPYTAINE_MODES = {"surge": 1, "heave": 2, "pitch": 3, "piston": 4}


def lab_buoy():
    return owc_py.HydroDatabase.read_table(LAB_BUOY, symmetry_tolerance=0.10)


def arrays(db, **changes):
    """The database's arrays as from_arrays keywords, with `changes` replacing some."""
    fields = dict(
        dofs=db.dofs,
        omega=db.omega,
        added_mass=db.added_mass,
        radiation_damping=db.radiation_damping,
        excitation=db.excitation,
        hydrostatic_stiffness=db.hydrostatic_stiffness,
        water_depth=db.water_depth,
        symmetry_tolerance=0.10,
    )
    fields.update(changes)
    return fields


def relative_lid(db, lid_centre_x):
    """The database with its piston as a lid relative to the hull (WAMIT's generalized-mode
    convention): q_rel = L q_abs, ξ_lid = ξ_piston − ξ_heave + x_c ξ_pitch; with T = L⁻¹ the
    matrices become Tᵀ M T and the forces Tᵀ X (the virtual work of the same motion)."""
    index = {d: k for k, d in enumerate(db.dofs)}
    lift = np.eye(len(db.dofs))
    lift[index["piston"], index["heave"]] = -1.0
    lift[index["piston"], index["pitch"]] = lid_centre_x
    t = np.linalg.inv(lift)
    congruence = lambda m: np.einsum("ji,...jk,kl->...il", t, m, t)  # noqa: E731
    return arrays(
        db,
        added_mass=congruence(db.added_mass),
        radiation_damping=congruence(db.radiation_damping),
        excitation=np.einsum("ji,wj->wi", t, db.excitation),
        hydrostatic_stiffness=congruence(db.hydrostatic_stiffness),
    )


def assert_same_table(got, want, relative=1e-6):
    """Equal to `relative` of each quantity's largest entry (WAMIT's files print 7 digits and the
    change of coordinates mixes entries)."""
    assert got.dofs == want.dofs
    np.testing.assert_allclose(got.omega, want.omega, rtol=1e-6)
    for name in ("added_mass", "radiation_damping", "excitation", "hydrostatic_stiffness"):
        g, w = getattr(got, name), getattr(want, name)
        assert np.max(np.abs(g - w)) <= relative * np.max(np.abs(w)), name


def test_a_lid_relative_wamit_piston_reads_back_to_the_absolute_table(tmp_path):
    original = lab_buoy()
    relative = owc_py.HydroDatabase.from_arrays(**relative_lid(original, 0.0))
    # WAMIT's lid-mode hydrostatics: C(heave, lid) = C(lid, lid) = ρ g S_lid.
    c = relative.hydrostatic_stiffness
    assert c[1, 3] == pytest.approx(c[3, 3], rel=1e-12)
    relative.write_wamit(tmp_path / "relative", rho=1000.0, g=9.81, water_depth=0.75)
    stem = tmp_path / "relative"
    back = owc_py.HydroDatabase.read_wamit(
        stem, WAMIT_MODES, rho=1000.0, g=9.81, symmetry_tolerance=0.10,
        piston_mode="relative_to_hull", lid_centre_x=0.0,
    )
    assert_same_table(back, original)
    assert "relative_to_hull" in back.notes["piston_mode"]
    # Unstated: detected from C37 = C77, the same result, and the note says so; with pitch the
    # change of coordinates needs the lid's centre.
    with pytest.raises(ValueError, match=r"`piston_mode`: .*needs the lid centre: give `lid_centre_x`"):
        owc_py.HydroDatabase.read_wamit(stem, WAMIT_MODES, rho=1000.0, g=9.81, symmetry_tolerance=0.10)
    detected = owc_py.HydroDatabase.read_wamit(
        stem, WAMIT_MODES, rho=1000.0, g=9.81, symmetry_tolerance=0.10, lid_centre_x=0.0
    )
    assert_same_table(detected, original)
    assert "detected" in detected.notes["piston_mode"]
    # Stated absolute, the hydrostatics contradict it: refused, naming the argument.
    with pytest.raises(ValueError, match=r"HydroDatabase\.read_wamit: `piston_mode`"):
        owc_py.HydroDatabase.read_wamit(
            stem, WAMIT_MODES, rho=1000.0, g=9.81, symmetry_tolerance=0.10, piston_mode="absolute"
        )
    with pytest.raises(ValueError, match=r"`piston_mode`: .*absolute.*relative_to_hull"):
        owc_py.HydroDatabase.read_wamit(stem, WAMIT_MODES, rho=1000.0, g=9.81, piston_mode="lid")


def test_an_irregular_frequency_is_refused_dropped_or_interpolated(tmp_path):
    original = lab_buoy()
    k = len(original.omega) // 2
    stem = tmp_path / "spiked"
    # The clean table's WAMIT files with a negative heave damping at one frequency (B33 of `.1`).
    original.write_wamit(stem, rho=1000.0, g=9.81, water_depth=0.75)
    lines = (tmp_path / "spiked.1").read_text().splitlines()
    period = 2 * np.pi / original.omega[k]
    changed = 0
    for i, line in enumerate(lines):
        parts = line.split()
        if len(parts) == 5 and abs(float(parts[0]) - period) < 1e-5 * period and parts[1:3] == ["3", "3"]:
            parts[4] = f"{-0.5 * abs(float(parts[4])):.6E}"
            lines[i] = "  ".join(parts)
            changed += 1
    assert changed == 1
    (tmp_path / "spiked.1").write_text("\n".join(lines) + "\n")
    read = lambda **kw: owc_py.HydroDatabase.read_wamit(  # noqa: E731
        stem, WAMIT_MODES, rho=1000.0, g=9.81, symmetry_tolerance=0.10, **kw
    )
    with pytest.raises(ValueError, match=r"irregular"):
        read()
    dropped = read(irregular_frequencies="drop")
    assert len(dropped.omega) == len(original.omega) - 1
    assert not np.any(np.isclose(dropped.omega, original.omega[k], rtol=1e-6))
    assert len(dropped.hygiene) >= 1 and any("drop" in line for line in dropped.hygiene), dropped.hygiene
    interpolated = read(irregular_frequencies="interpolate")
    assert len(interpolated.omega) == len(original.omega)
    b = interpolated.radiation_damping[:, 1, 1]
    assert b[k] == pytest.approx(0.5 * (b[k - 1] + b[k + 1]), rel=0.02 + abs(b[k + 1] - b[k - 1]) / b[k])
    assert any("interpolat" in line for line in interpolated.hygiene), interpolated.hygiene
    # A frequency window that leaves the bad row out needs no handling, and says what it kept.
    top = 0.5 * (original.omega[k - 1] + original.omega[k])
    windowed = read(frequency_range=[0.0, top])
    assert windowed.omega.max() < original.omega[k]
    assert any("frequency_range" in line or "band" in line for line in windowed.hygiene), windowed.hygiene
    with pytest.raises(ValueError, match=r"HydroDatabase\.read_wamit: `frequency_range`"):
        read(frequency_range=[2.0, 1.0])
    with pytest.raises(ValueError, match=r"HydroDatabase\.read_wamit: `irregular_frequencies`"):
        read(irregular_frequencies="ignore")
    # The clean table reads with nothing to report.
    assert lab_buoy().hygiene == []


@pytest.mark.parametrize("variant", ["origin", "shifted"])
def test_read_capytaine_equals_hydro_from_capytaine(variant):
    pytest.importorskip("xarray")
    pytest.importorskip("netCDF4")
    path = FIXTURES / variant / "dataset.nc"
    want = owc_py.hydro_from_capytaine(str(path), piston="piston__Heave", symmetry_tolerance=0.2)
    got = owc_py.HydroDatabase.read_capytaine(path, CAPYTAINE_MODES, symmetry_tolerance=0.2)
    assert_same_table(got, want, relative=1e-13)


def test_read_bemio_round_trips_owcs_own_file(tmp_path):
    original = lab_buoy()
    table = tmp_path / "lab_buoy.csv"
    original.write_table(table)
    import subprocess

    from conftest import owc_command

    out = tmp_path / "lab_buoy.h5"
    subprocess.run(
        owc_command() + ["convert", str(table), "--to", "bemio", "--output", str(out), "--symmetry-tolerance", "0.1"],
        check=True,
        capture_output=True,
    )
    back = owc_py.HydroDatabase.read_bemio(out, WAMIT_MODES, symmetry_tolerance=0.10)
    assert_same_table(back, original, relative=1e-13)
    with pytest.raises(ValueError, match=r"HydroDatabase\.read_bemio: `modes"):
        owc_py.HydroDatabase.read_bemio(out, {"heave": 0}, symmetry_tolerance=0.10)
    with pytest.raises((ValueError, FileNotFoundError, OSError), match=r"missing\.h5"):
        owc_py.HydroDatabase.read_bemio(tmp_path / "missing.h5", WAMIT_MODES)


def test_read_aqwa_equals_the_cli_conversion_of_the_same_file(tmp_path):
    import shutil
    import subprocess

    from conftest import owc_command

    fixture = FIXTURES / "aqwa" / "hull_lid.AH1"
    shutil.copy(fixture, tmp_path / "hull_lid.AH1")
    modes = {"surge": 1, "heave": 3, "pitch": 5, "piston": 9}
    got = owc_py.HydroDatabase.read_aqwa(tmp_path / "hull_lid.AH1", modes)
    assert got.dofs == ["surge", "heave", "pitch", "piston"]
    np.testing.assert_array_equal(got.omega, [1.0, 2.0, 3.0])
    assert "absolute" in got.notes["piston_mode"]
    case = tmp_path / "hull.toml"
    case.write_text(
        "[environment]\nwater_depth_m = 5.0\nwater_density_kg_m3 = 1025.0\ngravity_m_s2 = 9.81\n"
        '[hydrodynamics]\nformat = "aqwa"\nfiles = "hull_lid.AH1"\n'
        "modes = { surge = 1, heave = 3, pitch = 5, piston = 9 }\n"
    )
    table = tmp_path / "hull.csv"
    subprocess.run(owc_command() + ["convert", str(case), "--to", "owc", "--output", str(table)], check=True, capture_output=True)
    assert_same_table(got, owc_py.HydroDatabase.read_table(table), relative=1e-15)
    # The file's hydrostatics show an absolute piston (no hull–lid coupling): stating the lid
    # relative to the hull contradicts them; a DOF map off the structure's X, Z, RY is refused.
    with pytest.raises(ValueError, match=r"HydroDatabase\.read_aqwa: `piston_mode`"):
        owc_py.HydroDatabase.read_aqwa(tmp_path / "hull_lid.AH1", modes, piston_mode="relative_to_hull", lid_centre_x=0.0)
    with pytest.raises(ValueError, match=r"HydroDatabase\.read_aqwa: `modes\[\"surge\"\]`"):
        owc_py.HydroDatabase.read_aqwa(tmp_path / "hull_lid.AH1", {"surge": 2, "heave": 3})
