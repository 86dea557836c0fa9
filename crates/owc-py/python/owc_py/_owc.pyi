"""Type stubs of the compiled module. Units: SI; complex amplitudes e^{+iωt}."""
from os import PathLike
from typing import Any, Literal, Optional, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

class SolverError(RuntimeError):
    """A solve of the owc engine failed."""

class NewtonError(SolverError):
    """Newton did not converge on a time step."""
    time_s: float
    iterations: int
    scaled_correction: float

class Columns(dict[str, Any]):
    """Result rows as {column: array} (numbers float64, counts int64, text a list of str), with
    the result file whose columns they are. Made by the engine's solves (not built by hand);
    copies and pickles keep the kind."""
    kind: str
    """"frequency_domain", "time_domain", "time_series", "sea_states", "power_matrix",
    "annual_energy" or "irregular_time_domain" (the names of ``columns(kind)``)."""

class HydroDatabase:
    """Added mass, radiation damping, excitation and hydrostatics of a set of DOFs."""
    @staticmethod
    def from_arrays(
        dofs: Sequence[str],
        omega: npt.ArrayLike,
        added_mass: npt.ArrayLike,
        radiation_damping: npt.ArrayLike,
        excitation: npt.ArrayLike,
        hydrostatic_stiffness: npt.ArrayLike,
        *,
        excitation_towards_negative_x: Optional[npt.ArrayLike] = None,
        water_depth: Optional[float] = None,
        rho: Optional[float] = None,
        g: Optional[float] = None,
        source: Optional[str] = None,
        symmetry_tolerance: Optional[float] = 0.05,
    ) -> HydroDatabase:
        """omega (nw,) rad/s; added_mass (nw, n, n) kg, kg·m, kg·m²; radiation_damping (nw, n, n)
        N·s/m, N·s, N·m·s/rad; excitation (nw, n) complex N/m, N·m/m, e^{+iωt}; hydrostatic_stiffness
        (n, n) N/m, N, N·m/rad; water_depth m, rho kg/m³, g m/s². TypeError for the wrong kind of
        value, ValueError for a wrong shape, a non-finite value or a broken rule (argument named)."""
    @staticmethod
    def read_table(path: str | PathLike[str], symmetry_tolerance: Optional[float] = 0.05) -> HydroDatabase: ...
    @staticmethod
    def from_table_string(text: str, symmetry_tolerance: Optional[float] = 0.05) -> HydroDatabase: ...
    def write_table(self, path: str | PathLike[str]) -> None:
        """Not over the file the database was read from (ValueError); all or nothing."""
    @staticmethod
    def read_wamit(
        stem: str | PathLike[str],
        modes: dict[str, int],
        *,
        length_scale: Optional[float] = None,
        reference_point: Optional[Sequence[float]] = None,
        heading: Optional[float] = None,
        iperout: Optional[int] = None,
        rotational_modes: Optional[Sequence[int]] = None,
        rho: Optional[float] = None,
        g: Optional[float] = None,
        water_depth: Optional[float] = None,
        hydrostatic_stiffness: Optional[npt.ArrayLike] = None,
        symmetry_tolerance: Optional[float] = 0.05,
        piston_mode: Optional[str] = None,
        lid_centre_x: Optional[float] = None,
        frequency_range: Optional[Sequence[float]] = None,
        irregular_frequencies: Optional[str] = None,
        repair: Optional[str] = None,
    ) -> HydroDatabase:
        """WAMIT STEM.1, STEM.3 (or .2), STEM.hst, STEM.out (docs/HYDRO_FORMATS.md); modes maps owc
        DOF names to WAMIT mode numbers (1–600); length_scale (ULEN) m (default: the .out's),
        reference_point (x, z) m (default (0, 0)), heading 0 (default) or 180 degrees, iperout 1
        (default) to 4, rotational_modes (default [4, 5, 6]), rho kg/m³ (default 1000), g m/s²
        (default 9.81), water_depth m (> 0; default inf, deep water). The case file's rules: a bool
        or a float for a mode number is a TypeError, a value out of range a ValueError, each
        naming the argument (`modes["piston"]`, `rotational_modes[0]`). piston_mode "absolute" or
        "relative_to_hull" (default: detected from the hydrostatics), lid_centre_x m,
        frequency_range [lo, hi] rad/s, irregular_frequencies "refuse" (default) | "drop" |
        "interpolate", repair "none" (default) | "symmetrize": the hygiene stage and piston
        conventions of a case; what changed is in `hygiene`."""
    @staticmethod
    def read_nemoh(
        directory: str | PathLike[str],
        modes: dict[str, int],
        *,
        reference_point: Optional[Sequence[float]] = None,
        heading: Optional[float] = None,
        hydrostatic_stiffness: Optional[npt.ArrayLike] = None,
        symmetry_tolerance: Optional[float] = 0.05,
        piston_mode: Optional[str] = None,
        lid_centre_x: Optional[float] = None,
        frequency_range: Optional[Sequence[float]] = None,
        irregular_frequencies: Optional[str] = None,
        repair: Optional[str] = None,
    ) -> HydroDatabase:
        """Nemoh RadiationCoefficients.tec, ExcitationForce.tec, KH.dat (e^{−iωt} conjugated)."""
    @staticmethod
    def read_capytaine(
        path: str | PathLike[str],
        modes: dict[str, int],
        *,
        reference_point: Optional[Sequence[float]] = None,
        heading: Optional[float] = None,
        hydrostatic_stiffness: Optional[npt.ArrayLike] = None,
        symmetry_tolerance: Optional[float] = 0.05,
        piston_mode: Optional[str] = None,
        lid_centre_x: Optional[float] = None,
        frequency_range: Optional[Sequence[float]] = None,
        irregular_frequencies: Optional[str] = None,
        repair: Optional[str] = None,
    ) -> HydroDatabase:
        """A Capytaine NetCDF export (NetCDF3 or 4); modes number its radiating_dof from 1; pitch
        moved from the file's rotation_center to owc's origin; e^{−iωt} conjugated."""
    @staticmethod
    def read_bemio(
        path: str | PathLike[str],
        modes: dict[str, int],
        *,
        reference_point: Optional[Sequence[float]] = None,
        heading: Optional[float] = None,
        hydrostatic_stiffness: Optional[npt.ArrayLike] = None,
        symmetry_tolerance: Optional[float] = 0.05,
        piston_mode: Optional[str] = None,
        lid_centre_x: Optional[float] = None,
        frequency_range: Optional[Sequence[float]] = None,
        irregular_frequencies: Optional[str] = None,
        repair: Optional[str] = None,
    ) -> HydroDatabase:
        """A BEMIO .h5 (writeBEMIOH5.m's layout); modes number the run's DOFs (WAMIT's: piston 7);
        reference_point (x, z) m the file's rotations are about (default (0, 0))."""
    @staticmethod
    def read_aqwa(
        path: str | PathLike[str],
        modes: dict[str, int],
        *,
        reference_point: Optional[Sequence[float]] = None,
        heading: Optional[float] = None,
        hydrostatic_stiffness: Optional[npt.ArrayLike] = None,
        symmetry_tolerance: Optional[float] = 0.05,
        piston_mode: Optional[str] = None,
        lid_centre_x: Optional[float] = None,
        frequency_range: Optional[Sequence[float]] = None,
        irregular_frequencies: Optional[str] = None,
        repair: Optional[str] = None,
    ) -> HydroDatabase:
        """An AQWA .AH1 (or the run's .LIS or stem); modes number structure k's DOFs 6k-5 … 6k;
        AQWA's phase lag at the COG and its COG reference moved to owc's e^{+iωt} about the origin."""
    def write_wamit(
        self,
        stem: str | PathLike[str],
        *,
        rho: Optional[float] = None,
        g: Optional[float] = None,
        water_depth: Optional[float] = None,
        description: Optional[str] = "written by owc_py",
    ) -> None:
        """STEM.1, STEM.3, STEM.hst, STEM.out with ULEN = 1 m, modes 1, 3, 5, 7; rho kg/m³, g m/s²,
        water_depth m (> 0, inf: deep water) default to the table's. All four files or none; a
        stem that is empty, a directory or hidden (`.x`), or the files the database was read
        from, are a ValueError."""
    def to_table_string(self) -> str: ...
    @property
    def dofs(self) -> list[str]: ...
    @property
    def hygiene(self) -> list[str]:
        """What the hygiene stage changed when the files were read, one line per change."""
    def irregular_frequencies(self, definiteness_tolerance: float) -> list[tuple[float, str]]:
        """The irregular frequencies (or defects like them) owc's reader finds, lowest first: (ω rad/s, evidence)."""
    @property
    def omega(self) -> npt.NDArray[np.float64]: """rad/s"""
    @property
    def added_mass(self) -> npt.NDArray[np.float64]: """(nw, n, n): kg, kg·m, kg·m²"""
    @property
    def radiation_damping(self) -> npt.NDArray[np.float64]: """(nw, n, n): N·s/m, N·s, N·m·s/rad"""
    @property
    def excitation(self) -> npt.NDArray[np.complex128]: """(nw, n) per unit amplitude, towards +x"""
    @property
    def excitation_towards_negative_x(self) -> Optional[npt.NDArray[np.complex128]]: ...
    @property
    def hydrostatic_stiffness(self) -> npt.NDArray[np.float64]: """(n, n): N/m, N, N·m/rad"""
    @property
    def water_depth(self) -> Optional[float]: """m"""
    @property
    def notes(self) -> dict[str, str]: ...

class Case:
    """A validated floating-OWC case (docs/CASE_FORMAT.md)."""
    @staticmethod
    def from_toml(path: str | PathLike[str]) -> Case: ...
    @staticmethod
    def from_dict(data: dict[str, Any], base_dir: Optional[str | PathLike[str]] = None, hydrodynamics: Optional[HydroDatabase] = None) -> Case:
        """numpy arrays and scalars accepted; TypeError (wrong kind of value) or ValueError
        (wrong value), each naming the field path in the pseudo-file `<dict>`, e.g.
        ``<dict>: field `body.mass_kg`: …``."""
    @property
    def name(self) -> str: ...
    @property
    def omega(self) -> npt.NDArray[np.float64]: """rad/s"""
    @property
    def models(self) -> list[str]: ...
    @property
    def hydrodynamics(self) -> HydroDatabase: ...
    def run_all(self) -> dict[str, Columns]:
        """Every result table the case produces, as `owc run` writes them (the run plan):
        {file name: {column: array}}, e.g. "frequency_domain.csv", "record_time_domain.csv"."""
    def run_frequency_domain(self) -> Columns:
        """{column: array}, the columns of frequency_domain.csv (owc_py.columns("frequency_domain"))."""
    def run_sea_states(self) -> dict[str, Optional[Columns]]:
        """{"sea_states", "power_matrix", "annual_energy"}: each {column: array} with the columns of
        sea_states.csv, power_matrix.csv, annual_energy.csv (owc_py.columns("sea_states"), …;
        Hm0 m, Te s, J W/m, P̄ W, σ m/rad/Pa/m³·s⁻¹, energy kWh/year), or None where the case has no
        [sea_state], [power_matrix] or [scatter]. ValueError if it has no sea state at all."""
    def run_time_domain(
        self, seas: Literal["regular", "irregular"] | None = None
    ) -> tuple[Columns, list[dict[str, Any]]]:
        """Regular waves: (rows like time_domain.csv, [{"model", "omega_rad_s", "series": {column:
        array}}]); irregular (the default for a case with irregular runs): (rows like
        irregular_time_domain.csv, [{"model", "sea_state", "seed", "series": {column: array}}]).
        Time s, displacements m or rad, pressure Pa, flux m³/s, power W, elevation m."""

def columns(kind: str) -> list[tuple[str, str, str]]:
    """(name, unit, description) of the columns of "frequency_domain", "time_domain", "comparison",
    "time_series", "sea_states", "power_matrix" (the same as "sea_states"), "annual_energy" or
    "irregular_time_domain"."""

def fit(
    case: str | PathLike[str],
    points: str | PathLike[str],
    free: dict[str, tuple[float, float]],
    model: str | None = None,
    leave_one_out: bool = True,
) -> dict[str, Any]:
    """Fits the free case fields {field path: (lower, upper)} to the measured points CSV by
    bounded least squares (docs/TUNING.md); the report as a dict, with ``case_text`` the
    calibrated case. ValueError names the field for bad input."""

def optimize(
    case: str | PathLike[str],
    objective: str,
    free: dict[str, tuple[float, float]],
    constraints: dict[str, float] | None = None,
    model: str | None = None,
    band_points: int = 21,
) -> dict[str, Any]:
    """Maximizes "cwr@T=…", "mean_cwr@…..…" or "aep" over the free case fields under amplitude
    constraints {"max_pitch_rad": …, "max_stroke_m": …, "max_pressure_pa": …}; the report as a
    dict, with ``case_text`` the optimized case."""
