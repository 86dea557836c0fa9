"""Bad input from Python: every case raises TypeError (wrong kind of value) or ValueError (right
kind, wrong value) — or FileNotFoundError for a missing file — with the field named; numpy
arrays and scalars are accepted where lists and numbers are expected; nothing crashes."""
import copy
import math
import re
import resource
import subprocess
import sys
import textwrap
import tomllib

import numpy as np
import pytest

import owc_py
from conftest import ROOT

CASES = ROOT / "cases"


def load(name):
    with open(CASES / name, "rb") as f:
        data = tomllib.load(f)
    data.setdefault("solve", {})["time_domain"] = False
    return data


LAB = load("lab_buoy.toml")
BBDB = load("bbdb_section.toml")
# Irregular runs in the time domain (the shipped case asks for them).
IRREGULAR = load("bbdb_prototype_irregular.toml")
IRREGULAR["solve"]["time_domain"] = True
# The lab buoy on two catenary lines (`[[body.catenary]]` is a list of dicts in a case dict).
MOORED = copy.deepcopy(LAB)
MOORED["body"]["catenary"] = [
    {"line_length_m": 1.23, "submerged_weight_n_per_m": 1.5, "fairlead_m": [-0.27, -0.3], "anchor_m": [-1.2, -0.75]},
    {"line_length_m": 1.23, "submerged_weight_n_per_m": 1.5, "fairlead_m": [0.27, -0.3], "anchor_m": [1.15, -0.75], "axial_stiffness_n": 5e4},
]


def edited(base, path, value):
    """A deep copy of `base` with the dotted `path` (list indices as ints) set to `value`, or
    deleted when `value` is DELETE."""
    data = copy.deepcopy(base)
    keys = [int(k) if k.isdigit() else k for k in path.split(".")]
    node = data
    for key in keys[:-1]:
        node = node.setdefault(key, {}) if isinstance(key, str) else node[key]
    if value is DELETE:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return data


DELETE = object()


def LENGTH(path, expected, got):
    """A wrong-length message: serde's (`wrong length: expected an array of length 2, got 3
    elements`) or the engine's own (`must be exactly 2 numbers …, got 3`)."""
    field = re.escape(f"field `{path}`: ")
    return re.compile(
        field + rf"(wrong length: expected an array of length {expected}, got {got} elements|must be exactly {expected} numbers .*got {got})"
    )

# (case dict, dotted path to edit, value, exception, text the message must hold)
DICT_CASES = [
    (LAB, "body.mass_kg", True, TypeError, "field `body.mass_kg`: wrong type: expected f64, got boolean `true` (a bool is not a number here)"),
    (LAB, "body.mass_kg", np.bool_(True), TypeError, "field `body.mass_kg`"),
    (LAB, "body.mass_kg", "31", TypeError, "field `body.mass_kg`: wrong type: expected f64, got string \"31\""),
    (LAB, "body.mass_kg", None, TypeError, "field `body.mass_kg`"),
    (LAB, "body.mass_kg", [31.0], TypeError, "field `body.mass_kg`"),
    (LAB, "body.mass_kg", np.array([31.0]), TypeError, "field `body.mass_kg`"),
    (LAB, "body.mass_kg", 10**400, ValueError, "field `body.mass_kg`: integer out of range"),
    (LAB, "body.mass_kg", -1.0, ValueError, "field `body.mass_kg`: must be finite and > 0 kg"),
    (LAB, "body.mass_kg", float("nan"), ValueError, "field `body.mass_kg`"),
    (LAB, "body.mass_kg", DELETE, ValueError, "field `body.mass_kg`: missing field"),
    (LAB, "body.mas_kg", 31.0, ValueError, "field `body.mas_kg`: unknown field `mas_kg`"),
    (LAB, "body", 5, TypeError, "field `body`: wrong type: expected struct BodySection"),
    (LAB, "body.centre_of_gravity_m", [0.0, -0.2, 1.0], ValueError, LENGTH("body.centre_of_gravity_m", 2, 3)),
    (LAB, "body.centre_of_gravity_m", [0.0, True], TypeError, "field `body.centre_of_gravity_m[1]`"),
    (LAB, "body.mooring_stiffness", [[0, 0, 0], [0, 0, 0], [0, 0, "x"]], TypeError, "field `body.mooring_stiffness[2][2]`"),
    (LAB, "body.mooring_stiffness", np.zeros((3, 2)), ValueError, LENGTH("body.mooring_stiffness[0]", 3, 2)),
    (LAB, "chamber.compressible", "no", TypeError, "field `chamber.compressible`: wrong type: expected a boolean"),
    (LAB, "chamber.compressible", 1, TypeError, "field `chamber.compressible`"),
    (LAB, "time_domain.periods", 80.0, TypeError, re.compile(r"field `time_domain\.periods`: wrong type: expected a whole number ≥ 0 \(an integer, without a decimal point\), got floating point `80(\.0)?`")),
    (LAB, "time_domain.periods", True, TypeError, "field `time_domain.periods`"),
    (LAB, "time_domain.periods", -5, ValueError, "field `time_domain.periods`: expected a whole number ≥ 0, got -5"),
    (LAB, "time_domain.periods", 10**400, ValueError, "field `time_domain.periods`: integer out of range"),
    (LAB, "solve.maximum_describing_function_iterations", 2**64, ValueError, "field `solve.maximum_describing_function_iterations`: integer out of range"),
    (LAB, "pto.area_m2", True, TypeError, "field `pto.area_m2`: wrong type: expected f64, got boolean `true`"),
    (LAB, "pto.area_m2", DELETE, ValueError, "field `pto.area_m2`: missing field"),
    (LAB, "pto.type", "windmill", ValueError, "field `pto.type`: unknown variant `windmill`, expected one of `linear_turbine`, `orifice`"),
    (LAB, "environment.water_depth_m", -0.75, ValueError, "field `environment.water_depth_m`: must be finite and > 0 m"),
    (LAB, "waves.periods_s", [1.0, float("nan")], ValueError, re.compile(r"field `waves\.periods_s(\[1\])?`: .*NaN")),
    (LAB, "waves.periods_s", "1.0", TypeError, "field `waves.periods_s`: wrong type: expected a sequence"),
    (LAB, "time_domain.chamber_law", 1, TypeError, "field `time_domain.chamber_law`: wrong type: expected a string"),
    (LAB, "chamber.free_surface_area_m2", 1j, TypeError, "field `chamber.free_surface_area_m2`: wrong type: expected f64, got a Python complex"),
    (BBDB, "hydrodynamics.polygons.pieces.0.2", [0.1, "a"], TypeError, "field `hydrodynamics.polygons.pieces[0][2][1]`"),
    (BBDB, "hydrodynamics.polygons.pieces.0.2", [0.1], ValueError, LENGTH("hydrodynamics.polygons.pieces[0][2]", 2, 1)),
    (BBDB, "hydrodynamics.polygons.pieces.0.2", False, TypeError, "field `hydrodynamics.polygons.pieces[0][2]`"),
    (BBDB, "hydrodynamics.mesh.minimum_panels_per_edge", 10**400, ValueError, "field `hydrodynamics.mesh.minimum_panels_per_edge`: integer out of range"),
    (BBDB, "hydrodynamics.mesh.minimum_panels_per_edge", 4.0, TypeError, "field `hydrodynamics.mesh.minimum_panels_per_edge`"),
    (MOORED, "body.catenary.1.line_length_m", -1.0, ValueError, "field `body.catenary[1].line_length_m`: must be finite and > 0 m"),
    (MOORED, "body.catenary.1.line_length_m", "1.23", TypeError, "field `body.catenary[1].line_length_m`: wrong type"),
    (MOORED, "body.catenary.0.fairlead_m", [0.0, True], TypeError, "field `body.catenary[0].fairlead_m[1]`"),
    (MOORED, "body.catenary.0.anchor_m", [-1.2, -0.75, 0.0], ValueError, LENGTH("body.catenary[0].anchor_m", 2, 3)),
    (MOORED, "body.catenary.1.diameter_m", 0.01, ValueError, "field `body.catenary[1].diameter_m`: unknown field `diameter_m`"),
    (MOORED, "body.catenary.0.line_length_m", 0.5, ValueError, "field `body.catenary[0]`: line 0 cannot reach"),
    (MOORED, "body.catenary.1.line_length_m", 0.5, ValueError, "field `body.catenary[0]`: line 0 is inextensible and would have to be taut"),
    (MOORED, "body.catenary.0.anchor_m", [1.0, -0.75], ValueError, "field `body.catenary`: every anchor lies on the downwave (+x) side"),
    (IRREGULAR, "time_domain.radiation", "constant", ValueError, "field `time_domain.radiation`: the case's sea states are run in the time domain"),
    (IRREGULAR, "time_domain.radiation", 2, TypeError, "field `time_domain.radiation`: wrong type"),
    (IRREGULAR, "time_domain.seeds", [1, 1], ValueError, "field `time_domain.seeds[1]`: seed 1 is listed twice"),
    (IRREGULAR, "time_domain.seeds", [1.5], TypeError, "field `time_domain.seeds[0]`"),
    (IRREGULAR, "time_domain.duration_s", 50.0, ValueError, "field `time_domain.duration_s`: 50 s leaves no record after the transient"),
    (IRREGULAR, "time_domain.time_series_sea_states", [9], ValueError, "field `time_domain.time_series_sea_states[0]`"),
    (LAB, "validation", {"file": "missing.csv", "source": "nowhere"}, ValueError, "field `validation.file`: cannot read"),
    (LAB, "validation", {"file": "lab_buoy_hydro.csv"}, ValueError, "field `validation.source`: missing field"),
]


@pytest.mark.parametrize(
    "base, path, value, error, text",
    DICT_CASES,
    ids=[f"{p}={v!r:.20}" for _, p, v, _, _ in DICT_CASES],
)
def test_case_dict_bad_value(base, path, value, error, text):
    with pytest.raises(error) as raised:
        owc_py.Case.from_dict(edited(base, path, value), base_dir=CASES)
    assert type(raised.value) is error  # not a subclass such as OverflowError
    message = str(raised.value)
    assert text.search(message) if isinstance(text, re.Pattern) else text in message, message
    assert "<dict>" in message


def test_case_dict_not_a_dict_and_non_str_keys():
    with pytest.raises(TypeError, match=r"<dict>: expected a dict with the fields of a case file, got sequence"):
        owc_py.Case.from_dict([LAB], base_dir=CASES)
    data = copy.deepcopy(LAB)
    data["body"][3] = 1.0
    with pytest.raises(TypeError, match=r"field `body`: keys must be str, got int 3"):
        owc_py.Case.from_dict(data, base_dir=CASES)


def test_case_dict_accepts_numpy_arrays_and_scalars():
    """numpy values where lists and numbers are expected give the same case as plain Python."""
    data = copy.deepcopy(LAB)
    data["waves"]["periods_s"] = np.asarray(data["waves"]["periods_s"])
    data["body"]["mass_kg"] = np.float64(data["body"]["mass_kg"])
    data["chamber"]["adiabatic_index"] = np.float32(1.5)  # exactly representable
    data_plain = copy.deepcopy(LAB)
    data_plain["chamber"]["adiabatic_index"] = 1.5
    plain = owc_py.Case.from_dict(data_plain, base_dir=CASES)
    data["body"]["centre_of_gravity_m"] = np.asarray(data["body"]["centre_of_gravity_m"])
    data["chamber"]["compressible"] = np.bool_(True)
    data["solve"]["maximum_describing_function_iterations"] = np.int64(200)
    data["solve"]["models"] = np.asarray(data["solve"]["models"])
    data["time_domain"]["periods"] = np.uint16(80)
    data["hydrodynamics"]["table"] = CASES / data["hydrodynamics"]["table"]  # a pathlib.Path
    with_numpy = owc_py.Case.from_dict(data, base_dir=CASES)
    np.testing.assert_array_equal(with_numpy.omega, plain.omega)
    assert with_numpy.models == plain.models
    a, b = plain.run_frequency_domain(), with_numpy.run_frequency_domain()
    np.testing.assert_array_equal(a["capture_width_ratio"], b["capture_width_ratio"])


def test_section_mesh_too_large_is_refused_not_a_crash():
    """A billion panels per edge must be a ValueError naming the field (the engine's work and
    memory limits), not an abort of the interpreter: run in a child process so a crash fails
    this test only."""
    script = textwrap.dedent(
        f"""
        import tomllib, owc_py
        with open({str(CASES / "two_wall_owc.toml")!r}, "rb") as f:
            data = tomllib.load(f)
        data.setdefault("hydrodynamics", {{}}).setdefault("mesh", {{}})["minimum_panels_per_edge"] = 1_000_000_000
        try:
            owc_py.Case.from_dict(data, base_dir={str(CASES)!r})
        except ValueError as error:
            print("ValueError:", error)
        else:
            print("accepted")
        """
    )
    def limit_memory():  # a runaway allocation must not take the (shared) machine down with it
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))

    child = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300, preexec_fn=limit_memory
    )
    assert child.returncode == 0, f"interpreter died (code {child.returncode}): {child.stderr[:1500]}"
    assert child.stdout.startswith("ValueError:"), child.stdout
    # The engine names the table whose options drive the estimate and lists them.
    assert re.search(r"field `hydrodynamics\.mesh(\.minimum_panels_per_edge)?`", child.stdout), child.stdout
    assert "minimum_panels_per_edge" in child.stdout


# ---- HydroDatabase.from_arrays ------------------------------------------------------------

LAB_DB = owc_py.Case.from_toml(CASES / "lab_buoy.toml").hydrodynamics


def arrays(**changes):
    """from_arrays arguments of the lab database, with changes."""
    args = dict(
        dofs=LAB_DB.dofs,
        omega=LAB_DB.omega,
        added_mass=LAB_DB.added_mass,
        radiation_damping=LAB_DB.radiation_damping,
        excitation=LAB_DB.excitation,
        hydrostatic_stiffness=LAB_DB.hydrostatic_stiffness,
        excitation_towards_negative_x=LAB_DB.excitation_towards_negative_x,
        water_depth=0.75,
        rho=1000.0,
        g=9.81,
        symmetry_tolerance=0.10,
    )
    args.update(changes)
    return args


def with_value(array, index, value):
    out = np.array(array, copy=True)
    out[index] = value
    return out


NW, N = LAB_DB.added_mass.shape[0], LAB_DB.added_mass.shape[1]
ARRAY_CASES = [
    (dict(water_depth=-0.75), ValueError, "`water_depth` must be finite and > 0 m, got -0.75"),
    (dict(water_depth=float("nan")), ValueError, "`water_depth` must be finite and > 0 m, got NaN"),
    (dict(water_depth=True), TypeError, "`water_depth`: wrong type: expected f64, got boolean `true` (a bool is not a number here)"),
    (dict(water_depth="0.75"), TypeError, "`water_depth`: wrong type: expected f64, got string \"0.75\""),
    (dict(rho=0.0), ValueError, "`rho` must be finite and > 0 kg/m³"),
    (dict(g=float("inf")), ValueError, "`g` must be finite and > 0 m/s²"),
    (dict(g=10**400), ValueError, "`g`: "),
    (dict(symmetry_tolerance=float("nan")), ValueError, "`symmetry_tolerance` must be finite and ≥ 0"),
    (dict(symmetry_tolerance=-0.1), ValueError, "`symmetry_tolerance` must be finite and ≥ 0"),
    (dict(omega=LAB_DB.omega[::-1].copy()), ValueError, "`omega`[1] = "),
    (dict(omega=with_value(LAB_DB.omega, 0, 0.0)), ValueError, "`omega`[0] = 0 rad/s: frequencies must be > 0"),
    (dict(omega=with_value(LAB_DB.omega, 3, float("nan"))), ValueError, "`omega`[3] = nan: every value must be finite"),
    (dict(omega=LAB_DB.omega[None, :]), ValueError, "`omega`: expected shape (nw,)"),
    (dict(added_mass=LAB_DB.added_mass[:, :, 0].copy()), ValueError, f"`added_mass`: expected shape (nw, n, n) = ({NW}, {N}, {N}), got ({NW}, {N})"),
    (dict(radiation_damping=LAB_DB.radiation_damping[1:].copy()), ValueError, f"`radiation_damping`: expected shape (nw, n, n) = ({NW}, {N}, {N}), got ({NW - 1}, {N}, {N})"),
    (dict(excitation=LAB_DB.excitation[:, :3].copy()), ValueError, f"`excitation`: expected shape (nw, n) = ({NW}, {N}), got ({NW}, 3)"),
    (dict(excitation_towards_negative_x=LAB_DB.excitation[:-1].copy()), ValueError, "`excitation_towards_negative_x`: expected shape"),
    (dict(hydrostatic_stiffness=np.zeros((N, N + 1))), ValueError, f"`hydrostatic_stiffness`: expected shape (n, n) = ({N}, {N}), got ({N}, {N + 1})"),
    (dict(added_mass=with_value(LAB_DB.added_mass, (1, 2, 3), float("nan"))), ValueError, "`added_mass`[1, 2, 3] = nan: every value must be finite"),
    (dict(excitation=with_value(LAB_DB.excitation, (2, 0), complex(float("inf"), 0))), ValueError, "`excitation`[2, 0] = "),
    (dict(added_mass=LAB_DB.added_mass.astype(complex)), TypeError, "`added_mass`: expected real numbers, got complex ones"),
    (dict(hydrostatic_stiffness=np.zeros((N, N), dtype=bool)), TypeError, "`hydrostatic_stiffness`: expected numbers, got booleans"),
    (dict(radiation_damping=np.full((NW, N, N), "x")), TypeError, "`radiation_damping`: expected an array of numbers"),
    (dict(dofs="surge"), TypeError, "`dofs`: expected a list of DOF names, got the str 'surge'"),
    (dict(dofs=["surge", "heave", "heave", "piston"]), ValueError, "`dofs`: `heave` appears twice"),
    (dict(dofs=["surge", "heave", "roll", "piston"]), ValueError, "`dofs`: unknown DOF `roll`"),
    (dict(dofs=[1, 2, 3, 4]), TypeError, "`dofs`: expected a list of DOF names (str)"),
    # numpy reads [0.5, True] as floats: the bool is found in the list itself.
    (dict(hydrostatic_stiffness=[[0.0] * N] + [[0.0, True] + [0.0] * (N - 2)] + [[0.0] * N] * (N - 2)), TypeError, "`hydrostatic_stiffness`[1, 1]: wrong type: expected a number, got a bool"),
    (dict(omega=[True] + LAB_DB.omega.tolist()[1:]), TypeError, "`omega`[0]: wrong type"),
    (dict(source=3), TypeError, "`source`: wrong type: expected a string"),
]


@pytest.mark.parametrize("changes, error, text", ARRAY_CASES, ids=[next(iter(c)) + f"-{i}" for i, (c, _, _) in enumerate(ARRAY_CASES)])
def test_from_arrays_bad_argument(changes, error, text):
    with pytest.raises(error) as raised:
        owc_py.HydroDatabase.from_arrays(**arrays(**changes))
    assert type(raised.value) is error
    assert text in str(raised.value)


def test_from_arrays_accepts_nested_lists_and_numpy_scalars():
    db = owc_py.HydroDatabase.from_arrays(
        **arrays(
            omega=LAB_DB.omega.tolist(),
            added_mass=LAB_DB.added_mass.tolist(),
            hydrostatic_stiffness=LAB_DB.hydrostatic_stiffness.tolist(),
            water_depth=np.float64(0.75),
            rho=np.int64(1000),
        )
    )
    np.testing.assert_array_equal(db.added_mass, LAB_DB.added_mass)
    assert db.water_depth == 0.75


# ---- hydro_from_capytaine ----------------------------------------------------------------

xr = pytest.importorskip("xarray")
CPT_NAMES = {"surge": "hull__Surge", "heave": "hull__Heave", "pitch": "hull__Pitch", "piston": "piston__Heave"}


def capytaine_like(rotation_center=(0.0, 0.0, 0.0), **drop):
    """A dataset laid out like capytaine's fill_dataset (Multibody hull + piston), holding the
    lab buoy's table: e^{−iωt} excitation, dims (omega, influenced_dof, radiating_dof)."""
    names = [CPT_NAMES[d] for d in LAB_DB.dofs]
    ds = xr.Dataset(
        {
            "added_mass": (("omega", "influenced_dof", "radiating_dof"), LAB_DB.added_mass),
            "radiation_damping": (("omega", "influenced_dof", "radiating_dof"), LAB_DB.radiation_damping),
            "excitation_force": (
                ("omega", "wave_direction", "influenced_dof"),
                np.conj(np.stack([LAB_DB.excitation, LAB_DB.excitation_towards_negative_x], axis=1)),
            ),
        },
        coords={
            "omega": LAB_DB.omega,
            "wave_direction": [0.0, math.pi],
            "influenced_dof": names,
            "radiating_dof": names,
            "water_depth": 0.75,
            "rho": 1000.0,
            "g": 9.81,
        },
    )
    if rotation_center is not None:  # None: a dataset that does not record it
        ds = ds.assign_coords(
            body=["hull", "piston"],
            space_coordinate=["x", "y", "z"],
            rotation_center=(("body", "space_coordinate"), [list(rotation_center), [math.nan] * 3]),
        )
    for name in drop:
        ds = ds.drop_vars(name)
    return ds


def import_(ds, **kwargs):
    kwargs.setdefault("piston", "piston__Heave")
    kwargs.setdefault("hydrostatic_stiffness", LAB_DB.hydrostatic_stiffness)
    kwargs.setdefault("symmetry_tolerance", 0.10)
    return owc_py.hydro_from_capytaine(ds, **kwargs)


def test_capytaine_like_dataset_about_the_origin_is_the_table_bit_for_bit():
    db = import_(capytaine_like())
    np.testing.assert_array_equal(db.added_mass, LAB_DB.added_mass)
    np.testing.assert_array_equal(db.radiation_damping, LAB_DB.radiation_damping)
    np.testing.assert_array_equal(db.excitation, LAB_DB.excitation)
    np.testing.assert_array_equal(db.excitation_towards_negative_x, LAB_DB.excitation_towards_negative_x)


def test_one_wave_direction_left_as_a_scalar_coordinate():
    """`.sel(wave_direction=0.0)` leaves a scalar coordinate: towards +x only, nothing towards −x."""
    db = import_(capytaine_like().sel(wave_direction=0.0))
    np.testing.assert_array_equal(db.excitation, LAB_DB.excitation)
    assert db.excitation_towards_negative_x is None


def test_rotation_centre_transform_round_trips():
    """Coefficients moved from the origin to c by the inverse map (T⁻¹ has −c) and imported
    about c come back to the origin's (the transform and its sign, without a BEM solve)."""
    cx, cz = 0.07, -0.25
    t_inverse = np.eye(4)
    t_inverse[0, 2], t_inverse[1, 2] = -cz, cx  # ξ_0 = T⁻¹ ξ_c
    ds = capytaine_like(rotation_center=(cx, 0.0, cz))
    ds["added_mass"].values[:] = t_inverse.T @ LAB_DB.added_mass @ t_inverse
    ds["radiation_damping"].values[:] = t_inverse.T @ LAB_DB.radiation_damping @ t_inverse
    ds["excitation_force"].values[:] = ds["excitation_force"].values @ t_inverse
    db = import_(ds)
    np.testing.assert_allclose(db.added_mass, LAB_DB.added_mass, rtol=1e-12, atol=1e-12 * np.abs(LAB_DB.added_mass).max())
    np.testing.assert_allclose(db.excitation, LAB_DB.excitation, rtol=1e-12, atol=1e-12 * np.abs(LAB_DB.excitation).max())


CAPYTAINE_CASES = [
    (lambda: 42, {}, TypeError, "expected an xarray.Dataset (from capytaine's fill_dataset) or the path of its NetCDF export, got int"),
    (lambda: {"added_mass": 1}, {}, TypeError, "got dict"),
    (lambda: capytaine_like(excitation_force=True), {}, ValueError, "missing variable(s) ['excitation_force']"),
    (lambda: capytaine_like(radiation_damping=True, added_mass=True), {}, ValueError, "missing variable(s) ['added_mass', 'radiation_damping']"),
    (lambda: capytaine_like(), {"piston": "disc__Heave"}, ValueError, "no dof named 'disc__Heave' (the piston); the dataset's dofs are ['hull__Surge'"),
    (lambda: capytaine_like(), {"piston": 3}, TypeError, "`piston` must be a dof name (str), got int"),
    (lambda: capytaine_like(), {"dofs": {"sway": "hull__Surge"}}, ValueError, "`dofs` key 'sway' is not an owc DOF"),
    (lambda: capytaine_like(), {"dofs": {"surge": "hull__Sway"}}, ValueError, "`dofs['surge']`: no dof named 'hull__Sway'; the dataset's dofs are"),
    (lambda: capytaine_like(), {"dofs": ["surge"]}, TypeError, "`dofs` must be a dict"),
    (lambda: capytaine_like().isel(wave_direction=[1]), {}, ValueError, "no wave_direction 0 (waves towards +x)"),
    (lambda: capytaine_like().sel(wave_direction=math.pi), {}, ValueError, "no wave_direction 0 (waves towards +x); the dataset's directions are [3.14159"),
    (lambda: capytaine_like(rotation_center=None), {}, ValueError, "no `rotation_center` in the dataset"),
    (lambda: capytaine_like(rotation_center=(0.0, 0.0, -0.25)), {"dofs": {"heave": "hull__Heave", "pitch": "hull__Pitch", "piston": "piston__Heave"}, "hydrostatic_stiffness": LAB_DB.hydrostatic_stiffness[1:, 1:]}, ValueError, "needs surge"),
    (lambda: capytaine_like(rotation_center=(0.0, 0.0, -0.25)), {"rotation_center": (0.0, 0.0, 0.0)}, ValueError, "rotation_center=(0.0, 0.0, 0.0) m given, but the dataset says"),
    (lambda: capytaine_like().assign_coords(water_depth=math.nan), {}, ValueError, "`water_depth` must be finite and > 0 m, got NaN"),
    (lambda: capytaine_like().assign_coords(omega=np.r_[LAB_DB.omega[:-1], LAB_DB.omega[0]]), {}, ValueError, "`omega` repeats a frequency"),
    (lambda: capytaine_like().assign_coords(omega=-LAB_DB.omega), {}, ValueError, "`omega`[0] = "),
    (lambda: capytaine_like(rotation_center=None), {"rotation_center": (0.0, 0.0, True)}, TypeError, "`rotation_center`[2]: expected a number, got bool True"),
    (lambda: capytaine_like(rotation_center=None), {"rotation_center": "0 0 0"}, TypeError, "`rotation_center`: expected a number, got str"),
    (lambda: capytaine_like(), {"hydrostatic_stiffness": [[0.0] * 4] * 3 + [[0.0, 0.0, 0.0, True]]}, TypeError, "`hydrostatic_stiffness`[3, 3]: wrong type"),
]


@pytest.mark.parametrize("make, kwargs, error, text", CAPYTAINE_CASES, ids=[f"capytaine-{i}" for i in range(len(CAPYTAINE_CASES))])
def test_hydro_from_capytaine_bad_input(make, kwargs, error, text):
    ds = make()
    with pytest.raises(error) as raised:
        import_(ds, **kwargs)
    assert type(raised.value) is error
    assert text in str(raised.value)


def test_hydro_from_capytaine_missing_and_unreadable_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        import_(tmp_path / "missing.nc")
    text = tmp_path / "table.nc"
    text.write_text("not netcdf\n")
    with pytest.raises(ValueError, match=r"table.nc: cannot be read as NetCDF"):
        import_(text)
