#!/usr/bin/env python3
"""Write the WAMIT and Nemoh fixtures of tests/fixtures/bem/ with Capytaine's own exporters.

The device is the OWC buoy of tools/capytaine_buoy.py (hull with surge, heave, pitch; the water
column as a rigid massless piston, PHYSICS.md section 10) on a coarse mesh at three frequencies,
for waves towards +x and -x.  Two variants:

- ``origin``: pitch about (x, z) = (0, 0), ULEN = 1 m;
- ``shifted``: pitch about (x, z) = (0.05, -0.10) m, ULEN = 2 m (a non-unit length scale and a
  non-zero reference point, which a reader must undo).

Each variant directory holds:
- ``dataset.nc``: the Capytaine dataset itself (NetCDF), read by owc_py.hydro_from_capytaine;
- ``owc.1``, ``owc.3``, ``owc.hst``: Capytaine 3.0's WAMIT writer (capytaine.io.wamit).  That writer
  knows the six rigid-body modes only; the piston is given WAMIT mode number 7 (a generalized mode,
  translational: its displacement is in metres) by extending the writer's mode table
  ``DOF_INDEX`` / ``DOF_TYPE``; the rows themselves are written by Capytaine's functions.  Its
  ``.hst`` writer wants a 6x6 rigid-body matrix (and divides by rho g L^(k+1) instead of the
  manual's rho g L^k), so ``.hst`` rows are written here with the manual's normalisation and
  Capytaine's number format;
- ``reference.csv``: the same dataset read by ``owc_py.hydro_from_capytaine`` (which moves the
  pitch reference to owc's origin and conjugates the excitation), as an owc table at full
  precision: what a reader of the WAMIT and Nemoh files must reproduce (to their printed digits);
- ``nemoh/``: ``capytaine.export_dataset(..., format="nemoh")`` (RadiationCoefficients.tec,
  ExcitationForce.tec) and ``KH.dat`` (written here in the format of Capytaine's
  ``_hydrostatics_writer``, since the multibody dataset holds no per-body hydrostatics).

The hydrostatic stiffness is the closed form of tools/capytaine_buoy.py about the origin, moved to
the variant's rotation centre (C_c = T^-T C_0 T^-1), so that a reader moving it back recovers it.

Usage:  python tools/bem_format_fixtures.py [--output tests/fixtures/bem]   (about 1 min on 2 cores)

``--aqwa-listing`` writes instead ``aqwa/hull_lid.LIS`` (pure Python, no Capytaine): the committed
AQWA database ``aqwa/hull_lid.AH1`` (a hull and a lid structure with round numbers) printed in the
page layout of AQWA-LINE 2020 R1's listing, so that owc's .LIS reader must reproduce the .AH1
reading exactly.  Every number is checked to be exact at the listing's precision (matrices five
significant digits, forces three, phases 0.01 degree) before it is written.  The listing's
coupling blocks are titled ``ADDED MASS FOR FORCE ON STR#m DUE TO MOTION OF STR#k``; structure 2's
force tables break each heading across two pages (the direction printed on its first row only).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

if "--aqwa-listing" not in sys.argv:
    import numpy as np
    import xarray as xr
    import capytaine as cpt
    import capytaine.io.wamit as wamit

    import capytaine_buoy as buoy  # noqa: E402

OMEGAS = [3.0, 4.5, 6.0]
NAMES = {"hull__Surge": "Surge", "hull__Heave": "Heave", "hull__Pitch": "Pitch", "piston__Heave": "Piston"}
VARIANTS = {"origin": ((0.0, 0.0, 0.0), 1.0), "shifted": ((0.05, 0.0, -0.10), 2.0)}


def solve(rotation_center):
    hull, piston, _ = buoy.build_bodies(n_theta=16, n_wall=4, n_bottom=2, n_disc_r=3)
    hull = cpt.FloatingBody(
        mesh=hull.mesh,
        dofs=cpt.rigid_body_dofs(only=["Surge", "Heave", "Pitch"], rotation_center=rotation_center),
        center_of_mass=(0, 0, buoy.Z_COG),
        name="hull",
    )
    owc = cpt.Multibody([hull, piston], name="owc")
    test_matrix = xr.Dataset(coords={
        "omega": OMEGAS,
        "wave_direction": [0.0, math.pi],
        "radiating_dof": list(owc.dofs),
        "water_depth": [buoy.DEPTH],
        "rho": [buoy.RHO],
        "g": [buoy.G],
    })
    ds = cpt.BEMSolver(method="direct").fill_dataset(test_matrix, owc, progress_bar=False, hydrostatics=False)
    return ds.squeeze([d for d in ("water_depth", "rho", "g") if d in ds.dims])


def stiffness_about(rotation_center):
    """Closed-form C about the origin (surge, heave, pitch, piston), moved to the rotation centre."""
    c0, _, _ = buoy.hydrostatics()
    cx, cz = rotation_center[0], rotation_center[2]
    t = np.eye(4)  # xi_c = T xi_0
    t[0, 2] = cz
    t[1, 2] = -cx
    ti = np.linalg.inv(t)
    return ti.T @ c0 @ ti


def write_wamit(ds, c, stem, length):
    wamit.DOF_INDEX.setdefault("Piston", 7)
    wamit.DOF_TYPE.setdefault("Piston", "trans")
    renamed = ds.assign_coords(
        radiating_dof=[NAMES[str(d)] for d in ds["radiating_dof"].values],
        influenced_dof=[NAMES[str(d)] for d in ds["influenced_dof"].values],
    )
    wamit.export_wamit_1(renamed, stem + ".1", length_scale=length)
    wamit._export_wamit_excitation_force(renamed, "excitation_force", stem + ".3", length_scale=length)
    order = ["Surge", "Heave", "Pitch", "Piston"]
    with open(stem + ".hst", "w") as f:
        for i, di in enumerate(order):
            for j, dj in enumerate(order):
                # WAMIT manual: C_ij / (rho g L^k), k = 2, 3, 4 (one less than for added mass: C33
                # is N/m = rho g L^2).  Capytaine 3.0's export_wamit_hst uses k = 3, 4, 5, which is
                # off by one power of L when ULEN != 1.
                mi, mj, k = wamit.get_dof_index_and_k(di, dj)
                f.write(f"{mi:5d} {mj:5d} {c[i, j] / (buoy.RHO * buoy.G * length**(k - 1)):12.6e}\n")


def write_nemoh(ds, c, directory):
    cpt.export_dataset(directory, ds, format="nemoh")
    np.savetxt(os.path.join(directory, "KH.dat"), c, fmt="%1.6E")


def read_ah1(path):
    """The sections of an AQWA .AH1: header (headings, frequencies) and records by section name."""
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f]
    header, sections, current = [], {}, None
    for line in lines:
        text = line.strip()
        if not text or (current is None and text.startswith("*")):
            continue
        if text[0].isalpha():
            current = text
            sections[current] = []
        elif current is None:
            header.extend(text.split())
        else:
            sections[current].append(text.split())
    headings = [float(h) for h in header[3:3 + int(header[1])]]
    frequencies = [float(w) for w in header[3 + int(header[1]):3 + int(header[1]) + int(header[2])]]
    return headings, frequencies, sections


def matrix_records(rows, indices):
    """Records of `indices` integers then 36 numbers over six lines: {indices: [36 floats]}."""
    out = {}
    for r in range(0, len(rows), 6):
        key = tuple(int(v) for v in rows[r][:indices])
        values = [float(v) for v in rows[r][indices:]]
        for row in rows[r + 1:r + 6]:
            values.extend(float(v) for v in row)
        out[key] = values
    return out


def exact(value, text):
    """`text`, the listing's print of `value`, after checking it prints `value` exactly."""
    if float(text) != value:
        raise SystemExit(f"{value} is not exact in the listing's print {text!r}")
    return text


def e4(v):
    return exact(v, f"{v:.4E}")


def lis_matrix(title, values, indent=51):
    """A titled 6x6 matrix as the listing prints it (labels X ... RZ, five significant digits)."""
    out = ["", "", " " * indent + title, " " * indent + "-" * len(title.strip()), "", ""]
    out.append("                       X            Y             Z            RX            RY            RZ")
    out.append("                   " + "-" * 81)
    for i, label in enumerate(["X", "Y", "Z", "RX", "RY", "RZ"]):
        out.append("")
        out.append(f"{label:>13s}    " + "".join(f"{e4(v):>14s}" for v in values[6 * i:6 * i + 6]))
    return out


def spaced(text):
    """A title with its letters spaced out, as the listing's page titles."""
    return "   ".join(" ".join(word) for word in text.split(" "))


def page(title_lines):
    return ["1"] + title_lines


def write_aqwa_listing(output):
    source = os.path.join(output, "aqwa", "hull_lid.AH1")
    headings, omegas, sec = read_ah1(source)
    general = [float(v) for v in sec["GENERAL"][0][1:4]]
    cog = {int(r[0]): [float(v) for v in r[1:4]] for r in sec["COG"]}
    volume = {int(r[0]): float(r[1]) for r in sec["DISPLACEMENT"]}
    structures = sorted(cog)
    stiffness = matrix_records(sec["HYDSTIFFNESS"], 1)
    added = matrix_records(sec["ADDEDMASS"], 3)
    damping = matrix_records(sec["DAMPING"], 3)
    low = matrix_records(sec["ADDEDMASS_LF"], 2)
    low_damping = matrix_records(sec["DAMPING_LF"], 2)
    high = matrix_records(sec["ADDEDMASS_HF"], 2)
    forces = {}
    rows = sec["FORCERAO"]
    for r in range(0, len(rows), 2):
        k, j, f = (int(v) for v in rows[r][:3])
        forces[(k, j, f)] = ([float(v) for v in rows[r][3:]], [float(v) for v in rows[r + 1]])
    depth, density, gravity = general

    lines = [
        " *********1*********2*********3*********4*********5*********6*********7*********8",
        " ******************* FIXTURE OF THE OWC AQWA .LIS READER (tools/bem_format_fixtures.py) ****",
        " ******************* LAYOUT OF AQWA-LINE 2020 R1: THE RUN OF tests/fixtures/bem/aqwa/hull_lid.AH1",
    ]
    lines += page([
        "                    * * * * E N V I R O N M E N T * * * *",
        "",
        f"                   WATER  DEPTH  . . . . . . . . . . . . . . . . = {exact(depth, f'{depth:10.4f}')}",
        "",
        f"                   DENSITY  OF  WATER  . . . . . . . . . . . . . = {exact(density, f'{density:10.3f}')}",
        "",
        f"                   ACCELERATION  DUE  TO GRAVITY . . . . . . . . = {exact(gravity, f'{gravity:10.3f}')}",
    ])
    waves_title = "    " + spaced("* * * * WAVE FREQUENCIES/PERIODS AND DIRECTIONS * * * *")
    table = [waves_title, "", " " + "-" * 102,
             " STRUCTURE    FREQUENCY FREQUENCY  PERIOD      WAVE      WAVE    MAX ELEM    DEPTH RATIOS    PARAMETERS",
             "              (RAD/SEC)  (HERTZ)  (SECONDS)   NUMBER    LENGTH     SIZE      D/L      K*D",
             " " + "-" * 102]
    for k in structures:
        for f, w in enumerate(omegas):
            first = f"{k:7d}" if f == 0 else " " * 7
            table.append(f"{first}{f + 1:6d}{exact(w, f'{w:10.5f}')}{w / (2 * math.pi):10.5f}"
                         f"{2 * math.pi / w:8.2f}   *UNDEFINED")
    table.append(" " + "-" * 102)
    lines += page(table)
    directions = [waves_title, "", " " + "-" * 102,
                  " STRUCTURE  DIRECTIONS" + "".join(f"{i + 1:8d}" for i in range(len(headings))),
                  " " + "-" * 102]
    for k in structures:
        directions.append(f"{k:7d}{'':14s}" + "".join(f"{exact(h, f'{h:8.2f}')}" for h in headings))
    directions.append(" " + "-" * 102)
    lines += page(directions)
    for k in structures:
        x, y, z = cog[k]
        lines += page([
            "  " + spaced("* * * * HYDROSTATIC PROPERTIES IN THE FREE FLOATING POSITION * * * *"),
            "",
            "                                       " + spaced("* * * * FOR STRUCTURE " + str(k) + " * * * *"),
            "",
            f"                                STRUCTURE C.O.G.            GX={exact(x, f'{x:10.4f}')}  GY={exact(y, f'{y:10.4f}')}  GZ={exact(z, f'{z:10.4f}')}",
            "",
            f"                                   MESH BASED DISPLACEMENT  . . . . . . . .   =   {volume[k]:.5E}",
        ])
    for k in structures:
        title = ["              " + spaced("* * * * HYDRODYNAMIC PARAMETERS FOR STRUCTURE " + str(k) + " * * * *"),
                 "", "                                          (WITH RESPECT TO STRUCTURE COG)", ""]
        lines += page(title + lis_matrix("STIFFNESS MATRIX", stiffness[(k,)]))
        for f, w in enumerate(omegas):
            body = list(title)
            body.append(f"                                    WAVE PERIOD = {2 * math.pi / w:7.3f}   WAVE FREQUENCY = {exact(w, f'{w:7.4f}')}")
            for name, records in (("ADDED  MASS", added), ("DAMPING", damping)):
                for j in structures:
                    if (k, j, f + 1) not in records:
                        continue
                    heading = name if j == k else f"{'ADDED MASS' if name == 'ADDED  MASS' else name} FOR FORCE ON STR#{k} DUE TO MOTION OF STR#{j}"
                    body += lis_matrix(heading, records[(k, j, f + 1)], 51 if j == k else 30)
            lines += page(body)
        table_title = "FROUDE KRYLOV + DIFFRACTION FORCES-VARIATION WITH WAVE PERIOD/FREQUENCY"
        head = title + ["", "                         " + table_title, "                         " + "-" * len(table_title),
                        " PERIOD   FREQ   DIRECTION          X                 Y                 Z                RX                RY                RZ",
                        " " + "-" * 133,
                        " (SECS)  (RAD/S) (DEGREES)    AMP      PHASE    AMP      PHASE    AMP      PHASE    AMP      PHASE    AMP      PHASE",
                        " " + "-" * 133, ""]
        for j, h in enumerate(headings):
            body = list(head)
            for f, w in enumerate(omegas):
                amplitudes, phases = forces[(k, j + 1, f + 1)]
                direction = exact(h, f"{h:10.2f}") if f == 0 else " " * 10
                cells = "".join(f"{exact(a, f'{a:10.2E}')}{exact(p, f'{p:8.2f}')}" for a, p in zip(amplitudes, phases))
                body.append(f"{2 * math.pi / w:8.2f}{exact(w, f'{w:8.3f}')}{direction}{cells}")
                if k == 2 and f == 1 and f + 1 < len(omegas):
                    # The heading runs on to the next page: its rows carry no direction there.
                    lines += page(body)
                    body = list(head)
            lines += page(body)
        low_high = ["      " + spaced("* * * * HYDRODYNAMIC PARAMETERS AT LOW & HIGH FREQUENCIES * * * *"), "",
                    "                                            " + spaced("FOR STRUCTURE " + str(k)), "",
                    "                                           (WITH RESPECT TO STRUCTURE COG)", "",
                    "                    WAVE FREQUENCY =    0.0018(RAD/S)     ENCOUNTER FREQUENCY =    0.0018(RAD/S)"]
        low_high += lis_matrix("ADDED MASS", low[(k, k)], 52) + lis_matrix("DAMPING", low_damping[(k, k)], 52)
        low_high += ["", "                    WAVE FREQUENCY =  100.0000(RAD/S)     ENCOUNTER FREQUENCY =  100.0000(RAD/S)"]
        for j in structures:
            if (k, j) in high:
                name = "ADDED MASS" if j == k else f"ADDED MASS FOR FORCE ON STR#{k} DUE TO MOTION OF STR#{j}"
                low_high += lis_matrix(name, high[(k, j)], 52 if j == k else 30)
        lines += page(low_high)
    lines += page(["", " FINISH"])
    target = os.path.join(output, "aqwa", "hull_lid.LIS")
    with open(target, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {target} from {source}", file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output", default="tests/fixtures/bem")
    parser.add_argument("--aqwa-listing", action="store_true",
                        help="write aqwa/hull_lid.LIS from aqwa/hull_lid.AH1 (no Capytaine needed)")
    args = parser.parse_args()
    if args.aqwa_listing:
        write_aqwa_listing(args.output)
        return
    for name, (centre, length) in VARIANTS.items():
        directory = os.path.join(args.output, name)
        os.makedirs(os.path.join(directory, "nemoh"), exist_ok=True)
        ds = solve(centre)
        c = stiffness_about(centre)
        dofs = list(ds["radiating_dof"].values)
        ds["hydrostatic_stiffness"] = xr.DataArray(
            c, dims=("influenced_dof", "radiating_dof"),
            coords={"influenced_dof": dofs, "radiating_dof": dofs},
        )
        cpt.export_dataset(os.path.join(directory, "dataset.nc"), ds, format="netcdf")
        from owc_py import hydro_from_capytaine

        hydro_from_capytaine(ds, piston="piston__Heave", symmetry_tolerance=0.2).write_table(os.path.join(directory, "reference.csv"))
        write_wamit(ds, c, os.path.join(directory, "owc"), length)
        write_nemoh(ds, c, os.path.join(directory, "nemoh"))
        with open(os.path.join(directory, "README.md"), "w") as f:
            f.write(
                f"Made by tools/bem_format_fixtures.py with Capytaine {cpt.__version__} (method=direct): "
                f"the OWC buoy of tools/capytaine_buoy.py, coarse mesh, omega = {OMEGAS} rad/s, waves "
                f"towards +x and -x; pitch about (x, z) = ({centre[0]}, {centre[2]}) m; WAMIT ULEN = {length} m; "
                "WAMIT modes 1 (surge), 3 (heave), 5 (pitch), 7 (piston); Nemoh columns 1-4 in the "
                "order hull__Surge, hull__Heave, hull__Pitch, piston__Heave.\n"
            )
        print(f"wrote {directory}", file=sys.stderr)


if __name__ == "__main__":
    main()
