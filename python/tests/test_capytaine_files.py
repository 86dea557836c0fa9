"""Capytaine's own NetCDF files through the owc command line (docs/HYDRO_FORMATS.md).

A tiny Capytaine run (the OWC buoy of tools/capytaine_buoy.py on the coarse mesh of
tools/bem_format_fixtures.py, pitch about (0.05, 0, -0.10) m) is written by Capytaine and xarray
as NetCDF3 and NetCDF4; `owc convert` of a case with ``format = "capytaine"`` must give the
database ``owc_py.hydro_from_capytaine`` gives for the same file, to rounding. owc's own NetCDF
and BEMIO files are read back by xarray and h5py (the libraries Capytaine and WEC-Sim users
have) with Capytaine's and BEMIO's conventions.
"""
import importlib.util
import math
import subprocess

import numpy as np
import pytest

import owc_py
from conftest import ROOT, owc_command

cpt = pytest.importorskip("capytaine")
xr = pytest.importorskip("xarray")

CENTRE = (0.05, 0.0, -0.10)
SYMMETRY = 0.2  # the coarse mesh's A and B are asymmetric by up to 6 %


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def dataset():
    """The fixtures' run (tools/bem_format_fixtures.py), with its closed-form stiffness."""
    import sys

    sys.path.insert(0, str(ROOT / "tools"))
    fixtures = load("bem_format_fixtures")
    ds = fixtures.solve(CENTRE)
    dofs = list(ds["radiating_dof"].values)
    ds["hydrostatic_stiffness"] = xr.DataArray(
        fixtures.stiffness_about(CENTRE),
        dims=("influenced_dof", "radiating_dof"),
        coords={"influenced_dof": dofs, "radiating_dof": dofs},
    )
    return ds


def netcdf3(ds, path):
    """Capytaine's export as NetCDF3 (64-bit offset): scipy's writer if installed, else netCDF4's."""
    from capytaine.io.xarray import separate_complex_values

    out = separate_complex_values(ds)
    for name in ("radiating_dof", "influenced_dof"):
        out[name] = out[name].astype(str)
    try:
        import scipy.io  # noqa: F401

        out.to_netcdf(path, engine="scipy")
    except ImportError:
        out.to_netcdf(path, engine="netcdf4", format="NETCDF3_64BIT")


def case_text(files, format="capytaine"):
    """A case of the fixtures' buoy reading `files` (the chamber's S_w is the piston's C / (rho g))."""
    return f"""[environment]
water_depth_m = 0.75
water_density_kg_m3 = 1000.0
gravity_m_s2 = 9.81
[waves]
height_m = 0.01
reference_width_m = 0.54
table_frequencies = true
[hydrodynamics]
format = "{format}"
files = "{files}"
modes = {{ surge = 1, heave = 2, pitch = 3, piston = 4 }}
symmetry_tolerance = {SYMMETRY}
[body]
mass_kg = 31.008
centre_of_gravity_m = [0.0, -0.20]
pitch_inertia_kg_m2 = 1.0047
[chamber]
free_surface_area_m2 = 0.1256637
air_volume_m3 = 0.02513274
water_depth_m = 0.30
[pto]
type = "linear_turbine"
conductance_m3_s_pa = 0.001
[solve]
models = ["sdof"]
"""


def convert(tmp_path, files):
    case = tmp_path / "case.toml"
    case.write_text(case_text(files))
    table = tmp_path / "from_capytaine.csv"
    run = subprocess.run(
        owc_command() + ["convert", str(case), "--to", "owc", "--output", str(table)],
        capture_output=True, text=True, cwd=ROOT,
    )
    assert run.returncode == 0, run.stderr
    return owc_py.HydroDatabase.read_table(table, symmetry_tolerance=SYMMETRY)


def close(a, b, name):
    """Equal to rounding of the largest entry (the pitch moved by T^T A T in Rust or in numpy)."""
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-13 * np.max(np.abs(b)), err_msg=name)


def assert_same(got, want):
    assert got.dofs == want.dofs == ["surge", "heave", "pitch", "piston"]
    np.testing.assert_array_equal(got.omega, want.omega)
    for name in ("added_mass", "radiation_damping", "excitation", "excitation_towards_negative_x",
                 "hydrostatic_stiffness"):
        a, b = getattr(got, name), getattr(want, name)
        scale = np.max(np.abs(b))
        # Both move the pitch to the origin by T^T A T in double precision, in other orders.
        assert np.max(np.abs(a - b)) <= 1e-13 * scale, name


@pytest.mark.parametrize("kind", ["netcdf3", "netcdf4"])
def test_capytaines_files_read_by_the_cli_equal_hydro_from_capytaine(dataset, tmp_path, kind):
    path = tmp_path / "run.nc"
    if kind == "netcdf3":
        netcdf3(dataset, path)
        assert path.read_bytes()[:3] == b"CDF"
    else:
        cpt.export_dataset(str(path), dataset, format="netcdf")  # Capytaine 3: NetCDF4
        assert path.read_bytes()[:4] == b"\x89HDF"
    want = owc_py.hydro_from_capytaine(str(path), piston="piston__Heave", symmetry_tolerance=SYMMETRY)
    got = convert(tmp_path, path.name)
    assert_same(got, want)
    assert got.water_depth == 0.75


def test_owcs_netcdf_is_read_by_xarray_with_capytaines_conventions(dataset, tmp_path):
    path = tmp_path / "run.nc"
    netcdf3(dataset, path)
    via_owc = tmp_path / "owc.nc"
    case = tmp_path / "case.toml"
    case.write_text(case_text(path.name))
    run = subprocess.run(owc_command() + ["convert", str(case), "--to", "capytaine", "-o", str(via_owc)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    want = owc_py.hydro_from_capytaine(str(path), piston="piston__Heave", symmetry_tolerance=SYMMETRY)
    # xarray (scipy or netCDF4 backend) reads owc's file, and hydro_from_capytaine with it.
    back = owc_py.hydro_from_capytaine(str(via_owc), piston="Piston", symmetry_tolerance=SYMMETRY)
    # owc's file holds owc's reading (Rust's T^T A T), want is Python's: equal to rounding.
    assert_same(back, want)
    with xr.open_dataset(via_owc) as opened:
        assert list(opened["radiating_dof"].values) == ["Surge", "Heave", "Pitch", "Piston"]
        # Capytaine's e^{-i omega t}: the file holds the conjugate of owc's excitation.
        x = opened["excitation_force"].sel(complex="re") + 1j * opened["excitation_force"].sel(complex="im")
        scale = np.max(np.abs(want.excitation))
        np.testing.assert_allclose(np.conj(x.isel(wave_direction=0).values), want.excitation, rtol=0, atol=1e-13 * scale)
        assert float(opened["wave_direction"][1]) == pytest.approx(math.pi, abs=0.0)


def test_owcs_bemio_file_has_the_layout_readbemioh5_reads(dataset, tmp_path):
    h5py = pytest.importorskip("h5py")
    path = tmp_path / "run.nc"
    netcdf3(dataset, path)
    case = tmp_path / "case.toml"
    case.write_text(case_text(path.name))
    out = tmp_path / "owc.h5"
    run = subprocess.run(owc_command() + ["convert", str(case), "--to", "bemio", "-o", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    want = owc_py.hydro_from_capytaine(str(path), piston="piston__Heave", symmetry_tolerance=SYMMETRY)
    rho, g = 1000.0, 9.81
    modes = [0, 2, 4, 6]  # surge, heave, pitch as rigid modes 1, 3, 5; the piston generalized mode 7
    with h5py.File(out, "r") as f:
        w = f["simulation_parameters/w"][()]
        np.testing.assert_array_equal(w, want.omega)
        assert f["body1/properties/dof"][()] == 7
        a = f["body1/hydro_coeffs/added_mass/all"][()]  # (row, column, frequency), / rho
        b = f["body1/hydro_coeffs/radiation_damping/all"][()]  # / (rho omega)
        re = f["body1/hydro_coeffs/excitation/re"][()]  # (mode, heading, frequency), / (rho g)
        im = f["body1/hydro_coeffs/excitation/im"][()]
        c = f["body1/hydro_coeffs/linear_restoring_stiffness"][()]
        assert list(f["simulation_parameters/wave_dir"][()]) == [0.0, 180.0]
    assert a.shape == (7, 7, len(w)) and re.shape == (7, 2, len(w))
    sel = np.ix_(modes, modes)
    close(np.moveaxis(a, 2, 0)[:, modes][:, :, modes] * rho, want.added_mass, "A")
    close(np.moveaxis(b, 2, 0)[:, modes][:, :, modes] * rho * w[:, None, None], want.radiation_damping, "B")
    close((re[modes, 0, :] + 1j * im[modes, 0, :]).T * rho * g, want.excitation, "X")
    close(c[sel] * rho * g, want.hydrostatic_stiffness, "C")
    # The modes owc does not have (sway, roll, yaw) are zero.
    assert not a[[1, 3, 5]].any() and not re[[1, 3, 5]].any()


def test_a_bemio_file_written_by_libhdf5_is_read(dataset, tmp_path):
    """h5py (libhdf5, old-style groups as MATLAB writes them) writes a file in writeBEMIOH5's
    layout with the dataset's numbers; the CLI reads it back to the same database."""
    h5py = pytest.importorskip("h5py")
    want = owc_py.hydro_from_capytaine(dataset, piston="piston__Heave", symmetry_tolerance=SYMMETRY)
    rho, g = 1000.0, 9.81
    w = want.omega
    n = 4
    path = tmp_path / "wecsim.h5"
    with h5py.File(path, "w", libver="earliest") as f:
        f["simulation_parameters/w"] = w.reshape(-1, 1)  # MATLAB writes vectors as N x 1
        f["simulation_parameters/T"] = (2 * np.pi / w).reshape(-1, 1)
        f["simulation_parameters/wave_dir"] = np.array([[0.0], [180.0]])
        f["simulation_parameters/water_depth"] = np.array([[0.75]])
        f["simulation_parameters/rho"] = np.array([[rho]])
        f["simulation_parameters/g"] = np.array([[g]])
        f["simulation_parameters/scaled"] = np.array([[0.0]])
        f["bem_data/code"] = np.bytes_("CAPYTAINE")
        f["body1/properties/name"] = np.bytes_("owc")
        f["body1/properties/dof"] = np.array([[float(n)]])
        f["body1/properties/dof_start"] = np.array([[1.0]])
        f["body1/properties/dof_end"] = np.array([[float(n)]])
        f["body1/hydro_coeffs/added_mass/all"] = np.moveaxis(want.added_mass / rho, 0, 2)
        f["body1/hydro_coeffs/added_mass/inf_freq"] = want.added_mass[-1] / rho
        f["body1/hydro_coeffs/radiation_damping/all"] = np.moveaxis(want.radiation_damping / (rho * w[:, None, None]), 0, 2)
        x = np.stack([want.excitation, want.excitation_towards_negative_x], axis=1) / (rho * g)  # (nw, 2, n)
        f["body1/hydro_coeffs/excitation/re"] = np.transpose(x.real, (2, 1, 0))
        f["body1/hydro_coeffs/excitation/im"] = np.transpose(x.imag, (2, 1, 0))
        f["body1/hydro_coeffs/linear_restoring_stiffness"] = want.hydrostatic_stiffness / (rho * g)
    text = case_text("wecsim.h5", format="bemio")
    case = tmp_path / "case.toml"
    case.write_text(text)
    table = tmp_path / "from_bemio.csv"
    run = subprocess.run(owc_command() + ["convert", str(case), "--to", "owc", "-o", str(table)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    got = owc_py.HydroDatabase.read_table(table, symmetry_tolerance=SYMMETRY)
    for name in ("added_mass", "radiation_damping", "excitation", "excitation_towards_negative_x",
                 "hydrostatic_stiffness"):
        np.testing.assert_allclose(getattr(got, name), getattr(want, name), rtol=1e-14, atol=0, err_msg=name)
