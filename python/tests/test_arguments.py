"""Every function argument of owc_py is read by one conversion layer with the rules of
Case.from_dict: a bool is not a number, a float is not a count, text is not a number (TypeError);
an integer too large for its type, a negative count, a value out of range (ValueError, never
OverflowError); each message names the function and the argument. Files written refuse empty or
hidden stems and their own inputs, and are written all or nothing. The sweep's errors keep the
real one; to_dataset checks that the rows are of the kind asked for."""
import copy
import os
import pickle
import re
import tomllib

import numpy as np
import pytest

import owc_py
import owc_py.sweep
import wide_band
from conftest import ROOT

CASES = ROOT / "cases"
BEM = ROOT / "tests" / "fixtures" / "bem" / "origin"
WAMIT_MODES = {"surge": 1, "heave": 3, "pitch": 5, "piston": 7}
NEMOH_MODES = {"surge": 1, "heave": 2, "pitch": 3, "piston": 4}
READ_WAMIT = "HydroDatabase.read_wamit: "


def read_wamit(**changes):
    """read_wamit of the Capytaine fixture (no .out: ULEN given), with changed arguments."""
    kwargs = dict(stem=BEM / "owc", modes=WAMIT_MODES, length_scale=1.0, symmetry_tolerance=0.2)
    kwargs.update(changes)
    return owc_py.HydroDatabase.read_wamit(**kwargs)


def raises_exactly(error, text, call):
    """`call()` raises exactly `error` (not a subclass such as OverflowError) whose message holds
    `text` (a str, or a compiled pattern searched for)."""
    with pytest.raises(Exception) as raised:
        call()
    assert type(raised.value) is error, f"{type(raised.value).__name__}: {raised.value}"
    message = str(raised.value)
    assert text.search(message) if isinstance(text, re.Pattern) else text in message, message
    return raised.value


# ---- HydroDatabase.read_wamit / read_nemoh ------------------------------------------------

READ_WAMIT_CASES = [
    # The bool was taken as mode 1: the piston got surge's coefficients.
    (dict(modes={"piston": True}), TypeError, READ_WAMIT + '`modes["piston"]`: wrong type: expected a whole number ≥ 0 (an integer, without a decimal point), got boolean `true` (a bool is not a number here)'),
    (dict(modes={"piston": np.bool_(True)}), TypeError, READ_WAMIT + '`modes["piston"]`: wrong type'),
    (dict(modes={"piston": 0}), ValueError, READ_WAMIT + '`modes["piston"]`: must lie in [1, 600] (a mode number of the files), got 0'),
    (dict(modes={"piston": 2**70}), ValueError, READ_WAMIT + '`modes["piston"]`: integer out of range'),
    (dict(modes={"surge": 1, "piston": 1}), ValueError, READ_WAMIT + '`modes["surge"]`: mode 1 is already piston'),
    (dict(modes="piston"), TypeError, READ_WAMIT + "`modes`: wrong type: expected a map, got string \"piston\""),
    (dict(modes={}), ValueError, READ_WAMIT + "`modes`: the DOF map names no DOF"),
    (dict(iperout=-1), ValueError, READ_WAMIT + "`iperout`: expected a whole number ≥ 0, got -1"),
    (dict(iperout=2**70), ValueError, READ_WAMIT + "`iperout`: integer out of range: 1.181e21 does not fit u64"),
    (dict(iperout=True), TypeError, READ_WAMIT + "`iperout`: wrong type"),
    (dict(iperout=2.0), TypeError, READ_WAMIT + "`iperout`: wrong type: expected a whole number"),
    (dict(iperout=5), ValueError, READ_WAMIT + "`iperout`: must be 1 (period, s), 2 (ω, rad/s), 3 (ω²L/g) or 4 (kL), got 5"),
    # The CLI refuses mode 0 (`hydrodynamics.rotational_modes[0]`); so does Python now.
    (dict(rotational_modes=[0]), ValueError, READ_WAMIT + "`rotational_modes[0]`: must lie in [1, 600] (a mode number), got 0"),
    (dict(rotational_modes=[4, True]), TypeError, READ_WAMIT + "`rotational_modes[1]`: wrong type"),
    (dict(rotational_modes=[4, -5]), ValueError, READ_WAMIT + "`rotational_modes[1]`: expected a whole number ≥ 0, got -5"),
    (dict(water_depth=-1.0), ValueError, READ_WAMIT + "`water_depth` must be > 0 m (inf: deep water), got -1"),
    (dict(water_depth=float("nan")), ValueError, READ_WAMIT + "`water_depth` must be > 0 m"),
    (dict(water_depth=True), TypeError, READ_WAMIT + "`water_depth`: wrong type: expected f64, got boolean `true`"),
    (dict(rho=True), TypeError, READ_WAMIT + "`rho`: wrong type: expected f64, got boolean `true`"),
    (dict(rho=-1000.0), ValueError, READ_WAMIT + "`rho` must be finite and > 0 kg/m³, got -1000"),
    (dict(g=10**400), ValueError, READ_WAMIT + "`g`: integer out of range"),
    (dict(length_scale=True), TypeError, READ_WAMIT + "`length_scale`: wrong type"),
    (dict(length_scale=-1.0), ValueError, READ_WAMIT + "`length_scale`: must be finite and > 0 m, got -1"),
    (dict(heading="0"), TypeError, READ_WAMIT + "`heading`: wrong type: expected f64, got string \"0\""),
    (dict(heading=True), TypeError, READ_WAMIT + "`heading`: wrong type"),
    (dict(reference_point=(0.0, 0.0, 0.0)), ValueError, READ_WAMIT + "`reference_point`: must be exactly 2 numbers [x, z] in m, got 3"),
    (dict(reference_point=(0.0, float("nan"))), ValueError, READ_WAMIT + "`reference_point[1]`: must be a finite number"),
    (dict(reference_point=(0.0, True)), TypeError, READ_WAMIT + "`reference_point[1]`: wrong type"),
    (dict(reference_point=0.0), TypeError, READ_WAMIT + "`reference_point`: wrong type: expected a sequence"),
    (dict(hydrostatic_stiffness=np.zeros((3, 3))), ValueError, READ_WAMIT + "`hydrostatic_stiffness`: must be 4×4 over the mapped DOFs (surge, heave, pitch, piston), got 3 rows"),
    (dict(hydrostatic_stiffness=np.zeros((4, 4), dtype=bool)), TypeError, READ_WAMIT + "`hydrostatic_stiffness[0][0]`: wrong type"),
    (dict(stem=None), TypeError, READ_WAMIT + "`stem`: wrong type: expected a string, got None"),
    (dict(stem=3), TypeError, READ_WAMIT + "`stem`: wrong type"),
    (dict(stem=""), ValueError, READ_WAMIT + "`stem` is empty: expected a path"),
    (dict(symmetry_tolerance=True), TypeError, READ_WAMIT + "`symmetry_tolerance`: wrong type"),
]


@pytest.mark.parametrize("changes, error, text", READ_WAMIT_CASES, ids=[f"{next(iter(c))}={c[next(iter(c))]!r:.24}" for c, _, _ in READ_WAMIT_CASES])
def test_read_wamit_bad_argument(changes, error, text):
    raises_exactly(error, text, lambda: read_wamit(**changes))


def test_read_wamit_arguments_as_numpy_values_and_defaults_read_the_same():
    plain = read_wamit(reference_point=(0.0, 0.0), heading=0.0, iperout=1, rotational_modes=[4, 5, 6])
    numpy = read_wamit(
        modes={k: np.int64(v) for k, v in WAMIT_MODES.items()},
        reference_point=np.zeros(2),
        heading=np.float64(0.0),
        iperout=np.uint8(1),
        rotational_modes=np.array([4, 5, 6]),
        rho=np.float32(1000.0),
        length_scale=np.int64(1),
    )
    assert plain.dofs == numpy.dofs == ["surge", "heave", "pitch", "piston"]
    np.testing.assert_array_equal(plain.added_mass, numpy.added_mass)
    np.testing.assert_array_equal(plain.excitation, numpy.excitation)


READ_NEMOH = "HydroDatabase.read_nemoh: "
READ_NEMOH_CASES = [
    (dict(modes={"piston": True}), TypeError, READ_NEMOH + '`modes["piston"]`: wrong type'),
    (dict(modes={"piston": -4}), ValueError, READ_NEMOH + '`modes["piston"]`: expected a whole number ≥ 0, got -4'),
    (dict(heading="0"), TypeError, READ_NEMOH + "`heading`: wrong type"),
    (dict(heading=90.0), ValueError, READ_NEMOH + "`heading`: must be 0 (the files' waves towards +x are owc's) or 180"),
    (dict(reference_point=[0.0]), ValueError, READ_NEMOH + "`reference_point`: must be exactly 2 numbers"),
    (dict(directory=None), TypeError, READ_NEMOH + "`directory`: wrong type"),
]


@pytest.mark.parametrize("changes, error, text", READ_NEMOH_CASES, ids=[f"nemoh-{i}" for i in range(len(READ_NEMOH_CASES))])
def test_read_nemoh_bad_argument(changes, error, text):
    kwargs = dict(directory=BEM / "nemoh", modes=NEMOH_MODES, symmetry_tolerance=0.2)
    kwargs.update(changes)
    raises_exactly(error, text, lambda: owc_py.HydroDatabase.read_nemoh(**kwargs))


# ---- writing files ------------------------------------------------------------------------

LAB_TABLE = CASES / "lab_buoy_hydro.csv"


@pytest.fixture
def table():
    return owc_py.HydroDatabase.read_table(LAB_TABLE, symmetry_tolerance=0.1)


WRITE_WAMIT = "HydroDatabase.write_wamit: "
WRITE_WAMIT_CASES = [
    # "" wrote the hidden files .1 .3 .hst .out into the working directory.
    (dict(stem=""), ValueError, WRITE_WAMIT + "`stem` is empty: expected a path"),
    (dict(stem=".hidden"), ValueError, WRITE_WAMIT + '`stem` = ".hidden" starts its name with a dot: the files written would be hidden'),
    (dict(stem="out/"), ValueError, WRITE_WAMIT + '`stem` = "out/" names a directory, not a file'),
    (dict(stem="out/."), ValueError, WRITE_WAMIT + '`stem` = "out/." names a directory, not a file'),
    (dict(stem=None), TypeError, WRITE_WAMIT + "`stem`: wrong type"),
    # Wrote "Water depth: -3" into the .out.
    (dict(water_depth=-3.0), ValueError, WRITE_WAMIT + "`water_depth` must be > 0 m (inf: deep water), got -3"),
    (dict(water_depth=True), TypeError, WRITE_WAMIT + "`water_depth`: wrong type"),
    (dict(rho=True), TypeError, WRITE_WAMIT + "`rho`: wrong type: expected f64, got boolean `true`"),
    (dict(g=0.0), ValueError, WRITE_WAMIT + "`g` must be finite and > 0 m/s², got 0"),
    (dict(g="9.81"), TypeError, WRITE_WAMIT + "`g`: wrong type"),
    (dict(description=3), TypeError, WRITE_WAMIT + "`description`: wrong type: expected a string"),
]


@pytest.mark.parametrize("changes, error, text", WRITE_WAMIT_CASES, ids=[f"write-{i}" for i in range(len(WRITE_WAMIT_CASES))])
def test_write_wamit_bad_argument_writes_nothing(table, tmp_path, monkeypatch, changes, error, text):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    kwargs = dict(stem="out/buoy")
    kwargs.update(changes)
    raises_exactly(error, text, lambda: table.write_wamit(**kwargs))
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["out"]


def test_write_wamit_deep_water_and_numpy_values(table, tmp_path):
    table.write_wamit(tmp_path / "deep", water_depth=float("inf"), rho=np.float64(1000.0), g=np.float32(9.81))
    assert "Water depth:        infinite" in (tmp_path / "deep.out").read_text()
    table.write_wamit(os.fspath(tmp_path / "finite"), water_depth=np.int64(3))
    assert re.search(r"Water depth:\s+3\.0+E0\s", (tmp_path / "finite.out").read_text())


def test_write_wamit_is_all_or_nothing(table, tmp_path):
    """A file that cannot be written (here `buoy.hst` is a directory) leaves no other file and
    no temporary behind; it wrote buoy.1 and buoy.3 before failing."""
    (tmp_path / "buoy.hst").mkdir()
    raises_exactly(ValueError, re.compile(r"`stem`: .*buoy\.hst: cannot write"), lambda: table.write_wamit(tmp_path / "buoy"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["buoy.hst"]


def test_write_wamit_refuses_to_overwrite_its_own_input(tmp_path):
    """A database read from WAMIT files cannot be written over them (or over a link to them)."""
    for name in ("owc.1", "owc.3", "owc.hst"):
        (tmp_path / name).write_bytes((BEM / name).read_bytes())
    database = read_wamit(stem=tmp_path / "owc")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    raises_exactly(ValueError, re.compile(r"`stem`: would overwrite .*owc\.1, a file this database was read from"), lambda: database.write_wamit(tmp_path / "owc"))
    (tmp_path / "link").mkdir()
    (tmp_path / "link" / "owc.3").symlink_to(tmp_path / "owc.3")
    raises_exactly(ValueError, "a file this database was read from", lambda: database.write_wamit(tmp_path / "link" / "owc"))
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
    database.write_wamit(tmp_path / "copy", rho=1000.0, g=9.81)  # elsewhere is fine
    assert (tmp_path / "copy.out").exists()


def test_write_table_refuses_its_input_and_empty_paths(tmp_path):
    path = tmp_path / "table.csv"
    path.write_bytes(LAB_TABLE.read_bytes())
    database = owc_py.HydroDatabase.read_table(path, symmetry_tolerance=0.1)
    raises_exactly(ValueError, "HydroDatabase.write_table: `path`: would overwrite", lambda: database.write_table(path))
    assert path.read_bytes() == LAB_TABLE.read_bytes()
    raises_exactly(ValueError, "HydroDatabase.write_table: `path` is empty", lambda: database.write_table(""))
    raises_exactly(TypeError, "HydroDatabase.write_table: `path`: wrong type", lambda: database.write_table(None))
    raises_exactly(ValueError, "names a directory", lambda: database.write_table(f"{tmp_path}/"))
    database.write_table(tmp_path / "copy.csv")
    assert owc_py.HydroDatabase.read_table(tmp_path / "copy.csv", symmetry_tolerance=0.1).dofs == database.dofs


# ---- the other functions' arguments -------------------------------------------------------

with open(CASES / "lab_buoy.toml", "rb") as _f:
    LAB = tomllib.load(_f)
LAB["solve"]["time_domain"] = False
LAB_CASE = owc_py.Case.from_toml(CASES / "lab_buoy.toml")

OTHER_CASES = [
    (lambda: owc_py.Case.from_toml(None), TypeError, "Case.from_toml: `path`: wrong type"),
    (lambda: owc_py.Case.from_toml(""), ValueError, "Case.from_toml: `path` is empty"),
    (lambda: owc_py.Case.from_dict(LAB, base_dir=1), TypeError, "Case.from_dict: `base_dir`: wrong type"),
    (lambda: owc_py.Case.from_dict(LAB, base_dir=CASES, hydrodynamics={"dofs": []}), TypeError, "Case.from_dict: `hydrodynamics`: expected a HydroDatabase, got dict"),
    (lambda: LAB_CASE.run_time_domain(seas=1), TypeError, "Case.run_time_domain: `seas`: wrong type: expected a string, got integer `1`"),
    (lambda: LAB_CASE.run_time_domain(seas="regulars"), ValueError, 'Case.run_time_domain: `seas` = "regulars" is unknown; expected "regular", "irregular"'),
    (lambda: owc_py.columns(1), TypeError, "columns: `kind`: wrong type"),
    (lambda: owc_py.columns("power"), ValueError, 'columns: `kind` = "power" is unknown'),
    (lambda: owc_py.HydroDatabase.read_table(None), TypeError, "HydroDatabase.read_table: `path`: wrong type"),
    (lambda: owc_py.HydroDatabase.from_table_string(None), TypeError, "HydroDatabase.from_table_string: `text`: wrong type"),
    (lambda: owc_py.HydroDatabase.from_table_string("", symmetry_tolerance=True), TypeError, "HydroDatabase.from_table_string: `symmetry_tolerance`: wrong type"),
]


@pytest.mark.parametrize("call, error, text", OTHER_CASES, ids=[t.split(":")[0] + f"-{i}" for i, (_, _, t) in enumerate(OTHER_CASES)])
def test_other_functions_bad_argument(call, error, text):
    raises_exactly(error, text, call)


def test_case_from_dict_errors_say_dict_not_a_path_under_base_dir():
    """A case from a dict is `<dict>`, not `…/cases/<dict>` (a file that does not exist)."""
    bad_value = copy.deepcopy(LAB)
    bad_value["body"]["mass_kg"] = -1.0  # an engine rule
    error = raises_exactly(ValueError, "field `body.mass_kg`", lambda: owc_py.Case.from_dict(bad_value, base_dir=CASES))
    assert str(error).startswith("<dict>: field `body.mass_kg`: must be finite and > 0 kg"), str(error)
    bad_type = copy.deepcopy(LAB)
    bad_type["body"]["mass_kg"] = True  # the converter's rule
    error = raises_exactly(TypeError, "field `body.mass_kg`", lambda: owc_py.Case.from_dict(bad_type, base_dir=CASES))
    assert str(error).startswith("<dict>: field `body.mass_kg`: wrong type"), str(error)
    # A relative file still resolves against base_dir, and its own errors name it.
    missing = copy.deepcopy(LAB)
    missing["hydrodynamics"]["table"] = "no_such_table.csv"
    error = raises_exactly(ValueError, "no_such_table.csv", lambda: owc_py.Case.from_dict(missing, base_dir=CASES))
    assert str(error).startswith("<dict>: field `hydrodynamics.table`"), str(error)
    assert str(CASES / "no_such_table.csv") in str(error)


# ---- owc_py.sweep -------------------------------------------------------------------------

def test_sweep_refuses_what_is_not_a_case_or_a_client():
    # Raised AttributeError from the code that renames errors, hiding the real fault.
    raises_exactly(TypeError, "power_matrices: `cases[0]`: expected an owc_py.Case, got int 1", lambda: owc_py.sweep.power_matrices([1, 2]))
    raises_exactly(TypeError, "power_matrices: `cases`: expected a sequence of owc_py.Case, got int", lambda: owc_py.sweep.power_matrices(5))
    raises_exactly(TypeError, "power_matrices: `cases`: expected a sequence of owc_py.Case, got str", lambda: owc_py.sweep.power_matrices("case.toml"))
    raises_exactly(TypeError, "solve_case: `case`: expected an owc_py.Case, got str 'lab_buoy.toml'", lambda: owc_py.sweep.solve_case("lab_buoy.toml"))
    raises_exactly(TypeError, "power_matrices: `client`: expected a dask.distributed.Client (with map and cancel) or None, got object", lambda: owc_py.sweep.power_matrices([LAB_CASE], client=object()))


class _Future:
    def __init__(self, error):
        self.error = error

    def result(self):
        raise self.error


class _FailingClient:
    """A client whose tasks all fail with the given exception (what a worker would send back)."""

    def __init__(self, error):
        self.error = error
        self.cancelled = None

    def map(self, function, cases, pure=False):
        return [_Future(self.error) for _ in cases]

    def cancel(self, futures):
        self.cancelled = futures


class _TwoArgumentError(Exception):
    def __init__(self, code, detail):
        super().__init__(f"{code}: {detail}")
        self.code = code


def test_sweep_failure_keeps_the_real_error():
    """The renamed error is chained to the original (`__cause__`), keeps its attributes, and an
    exception type that takes no single message still surfaces (as RuntimeError), chained."""
    newton = owc_py.NewtonError("Newton did not converge")
    newton.time_s, newton.iterations, newton.scaled_correction = 1.5, 50, 0.2
    client = _FailingClient(newton)
    error = raises_exactly(owc_py.NewtonError, "case 0 (`lab_buoy`): Newton did not converge", lambda: owc_py.sweep.power_matrices([LAB_CASE], client))
    assert error.__cause__ is newton
    assert (error.time_s, error.iterations, error.scaled_correction) == (1.5, 50, 0.2)
    assert client.cancelled is not None
    odd = _TwoArgumentError(7, "disk full")
    error = raises_exactly(RuntimeError, "case 0 (`lab_buoy`): _TwoArgumentError: 7: disk full", lambda: owc_py.sweep.power_matrices([LAB_CASE], _FailingClient(odd)))
    assert error.__cause__ is odd


# ---- to_dataset ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def sea_result(tmp_path_factory):
    directory = tmp_path_factory.mktemp("arguments")
    case = wide_band.case(
        directory,
        wide_band.database(),
        sea_state={"spectrum": "jonswap", "hm0_m": 0.05, "te_s": 1.3},
        power_matrix={"hm0_m": [0.02, 0.04], "te_s": [0.9, 1.2]},
    )
    return case.run_sea_states()


def test_result_parts_say_their_kind_and_pickle(sea_result):
    for part in ("sea_states", "power_matrix"):
        rows = sea_result[part]
        assert isinstance(rows, dict) and rows.kind == part
        assert list(rows) == [n for n, _, _ in owc_py.columns(part)]
        back = pickle.loads(pickle.dumps(rows))
        assert back.kind == part and list(back) == list(rows)
        np.testing.assert_array_equal(back["mean_power_w"], rows["mean_power_w"])
    assert LAB_CASE.run_frequency_domain().kind == "frequency_domain"


def test_to_dataset_checks_the_rows_are_of_the_kind(sea_result):
    pytest.importorskip("xarray")
    # One sea state × two models passed for a 1 × 1 "power matrix".
    raises_exactly(
        ValueError,
        "to_dataset: `result` holds sea_states rows (Case.run_sea_states()['sea_states']), not power_matrix rows",
        lambda: owc_py.to_dataset(sea_result["sea_states"], kind="power_matrix"),
    )
    raises_exactly(
        ValueError,
        re.compile(r"to_dataset: `result` holds power_matrix rows \(Case\.run_sea_states\(\)\['power_matrix'\]\), not frequency_domain rows: missing omega_rad_s.*; pass kind='power_matrix'"),
        lambda: owc_py.to_dataset(sea_result["power_matrix"]),
    )
    # A plain dict is checked by its columns.
    plain = dict(sea_result["power_matrix"])
    raises_exactly(ValueError, "to_dataset: `result`: not frequency_domain columns (Case.run_frequency_domain()): missing omega_rad_s", lambda: owc_py.to_dataset(plain))
    assert owc_py.to_dataset(plain, kind="power_matrix").sizes["hm0"] == 2


def test_to_dataset_bad_arguments(sea_result):
    pytest.importorskip("xarray")
    fd = LAB_CASE.run_frequency_domain()
    ragged = dict(fd)
    ragged["period_s"] = ragged["period_s"][:-1]
    n = len(fd["model"])
    raises_exactly(ValueError, f"to_dataset: `result`: column `period_s` holds {n - 1} values, column `model` {n}", lambda: owc_py.to_dataset(ragged))
    ragged_matrix = dict(sea_result["power_matrix"])
    ragged_matrix["te_s"] = np.append(ragged_matrix["te_s"], 1.5)
    raises_exactly(ValueError, "to_dataset: `result`: column `te_s` holds", lambda: owc_py.to_dataset(ragged_matrix, kind="power_matrix"))
    raises_exactly(TypeError, "to_dataset: `result`: expected a dict of result columns", lambda: owc_py.to_dataset([1, 2]))
    raises_exactly(TypeError, "to_dataset: `kind`: expected a str", lambda: owc_py.to_dataset(fd, kind=1))
    raises_exactly(ValueError, "to_dataset: `kind` = 'sea_states' is not one of 'frequency_domain', 'time_domain', 'power_matrix'", lambda: owc_py.to_dataset(fd, kind="sea_states"))
    assert owc_py.to_dataset(fd).sizes["omega"] == len(np.unique(fd["omega_rad_s"]))
