#!/usr/bin/env python3
"""Coefficient table of the seed's validation device, a pentagonal backward-bent duct buoy (BBDB)
at Table 1's wave-basin scale, computed with Capytaine (PHYSICS.md section 10).

The paper's numbers (seed Table 1 and section 3; Wu et al., the seed's ref. [39]): water depth
h = 0.75 m, model mass 30 kg, nozzle 45 mm (1.59e-3 m^2), mooring chain 1.23 m, wave height
H = 0.10 m.  The paper gives no lines, so every dimension below is this script's choice, made
from what a BBDB of that mass must be and from Masuda's BBDB layout (Masuda et al., OCEANS '88:
an air chamber over the rising leg of an L-shaped duct at the bow, the duct bent backward under
the hull and open at the stern, away from the waves; buoyancy above the horizontal leg):

* breadth B = 0.40 m (across the waves), draft D = 0.25 m, walls and plates 0.03 m thick (the
  direct method needs walls meshed as closed thin solids; 3 cm keeps the two faces of a wall no
  closer than the 2.2 cm panels), so the chamber and duct are 0.34 m wide inside;
* "pentagonal": the side section is a rectangle whose bow-keel corner is cut by a 45 degree
  chamfer of 0.08 m (five vertices); the duct's bend follows it, a wall thickness inside;
* the air chamber, 0.16 m long inside (x), sits at the bow over the duct's rising leg; the deck
  is 0.15 m above the still water level and the chamber's light casing rises to 0.30 m (air
  volume S_w x 0.30 m, written into the case): the water column's stroke with the hull held
  fixed reaches 0.2 m near its resonance (T = 2 s, the nozzle), and the roof must stay above it;
* the horizontal duct is 0.08 m high, between the 0.03 m floor plate and the underside of the
  solid buoyancy block that fills the hull aft of the chamber; it opens at the stern (+x);
* the stern's position is solved so that the displaced volume is 0.030 m^3 (mass 30 kg = rho V,
  free floating); nothing is adjusted to match any response.

Axes (PHYSICS.md section 1): waves travel towards +x; the bow (chamber front) at x = -0.25 m
faces them; the duct mouth faces +x; z = 0 at the still water level; the rotation centre of the
coefficients is the origin (owc's reference point, so no change of coordinates is needed).
DOFs: surge (m), heave (m), pitch (rad, right-handed about +y), piston (m, the chamber's free
surface as a massless rigid disc 1.5 cm below z = 0, one heave dof; the chamber's inner walls
end at the disc, so water lies below it only).

Hydrostatics are closed-form from the section polygons (see `hydrostatics`): the hull's
waterplane is the solid's (the chamber opening excluded), the piston's stiffness is rho g S_w.
The centre of gravity is put above the centre of buoyancy (x_G = x_B), at z_G = -0.10 m (a
hull ballasted on its floor), stable in pitch and in roll (both metacentric heights are
printed); the pitch radius of gyration about G is that of a uniform solid filling the hull's
outline (length x total height 0.40 m), sqrt((L^2 + H_tot^2)/12): an assumption.

Checks printed and written into the table's header before it is used (PHYSICS.md sections 8, 10):
reciprocity |M_ij - M_ji| / sqrt(M_ii M_jj) of A and B, and Haskind's relation in 3D finite depth,
B_jj = k / (8 pi rho g c_g) * integral over beta in [0, 2 pi) of |X_j(beta)|^2 (Newman 1962,
J. Ship Res. 6(1) 10-17; Mei, Stiassnie & Yue, Theory and Applications of Ocean Surface Waves,
section 8.7), with the excitation at 13 headings 0..180 degrees, mirrored (the hull is symmetric
in y), by the trapezoidal rule.

Output: an owc hydrodynamic table (docs/HYDRO_TABLE.md), e^{+i omega t} convention (Capytaine's
e^{-i omega t} excitation is conjugated).

Usage:  /work/main/.venv/bin/python tools/capytaine_bbdb.py [--output cases/bbdb_basin_hydro.csv] [--quick]

The shipped table: 2729 panels (2.2 cm), 66 frequencies, 13 headings; 30 min on 2 cores shared
with other jobs (about 8 s per frequency unloaded).  `--quick` (6 cm panels, 4 frequencies) runs in
seconds and only tests the script.  `--extend [--cache DIR]` continues the table above 9 rad/s
(see `extend`); its rows are not in the shipped table.  The run of 2026-12-24 (`--panel-size 0.015`:
5548 panels and a 945-panel lid over the whole waterplane, the chamber opening included; 12
frequencies 9.5-20 rad/s, 3-4 min each; output shipped as cases/bbdb_basin_extended_hydro.csv, the
default table with the rows appended, used by cases/bbdb_basin_irregular.toml) gives a smooth surge (Haskind within 0.7-16 %, B 149 -> 20 N s/m) and
pitch (within 8 % to 15 rad/s), but heave and piston damping that alternate from 10 rad/s on
(Haskind 0.36-1.67, B_heave 5.1, 1.1, 1.0, 1.2, 0.24, -0.25, 0.20, 1.6, 0.92, -1.7, 3.2 N s/m at
10-20 rad/s, where the physics says a few tenths and falling) and turn negative at 13 and 18 rad/s:
at the BEM's absolute accuracy (about 2 % of the largest damping entry, surge's 162 N s/m), with a
finer mesh (2729 -> 5548 panels moved B_heave(11.75) from -0.19 to +0.21) and the full lid alike.
The overlap rows differ from the shipped 2.2 cm table by up to 22 % in X at 9 rad/s (heave and
piston, small there): the shipped table's own mesh error at its top.  A radiation kernel needs
surge to about 20 rad/s (B still 50 % of its peak at 12) and heave and piston only to about
10 rad/s: see docs/TIME_DOMAIN.md ("Radiation memory", the BBDB basin table).  Mesh convergence
at omega = 5 rad/s, piston Haskind ratio: 1.10 (1288 panels), 1.08 (1824), 1.04 (2309), 1.03 (3877).
"""
import argparse
import datetime
import math
import os
import sys

import numpy as np
import xarray as xr
import capytaine as cpt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from capytaine_buoy import table_rows  # noqa: E402  (the Capytaine dataset -> owc table rows)

RHO = 1000.0  # water density, kg/m^3
G = 9.81  # gravity, m/s^2
DEPTH = 0.75  # water depth h, m (seed Table 1)
MASS = 30.0  # model mass, kg (seed Table 1)

# --- this script's choices (see the module docstring) ---
BREADTH = 0.40  # B, m: outer breadth across the waves; the case's reference width
DRAFT = 0.25  # D, m
WALL = 0.03  # thickness of every wall and plate, m
CHAMFER = 0.08  # 45 degree cut of the bow-keel corner (the pentagon's fifth side), m
X_BOW = -0.25  # outer face of the bow (chamber front wall), m
CHAMBER_LENGTH = 0.16  # inside length of the air chamber along x, m
DUCT_HEIGHT = 0.08  # inside height of the horizontal duct, m
DECK_HEIGHT = 0.15  # deck above the still water level, m (hull outline for the radius of gyration)
ROOF_HEIGHT = 0.30  # chamber roof above the still water level, m (air volume)
Z_COG = -0.10  # centre of gravity, m
PISTON_DEPTH = 0.015  # piston disc below the still water level, m (PHYSICS section 10)
N_HEADINGS = 13  # wave directions 0..pi for the Haskind check
LID_DEPTH = 0.005  # the extension's lid (irregular-frequency removal) below the still water level, m
DOF_NAMES = ["surge", "heave", "pitch", "piston"]

INNER = BREADTH - 2 * WALL  # inside breadth of the chamber and duct, m
X_FRONT_IN = X_BOW + WALL  # inner face of the bow wall, m
X_REAR = X_FRONT_IN + CHAMBER_LENGTH  # chamber rear face = front of the buoyancy block, m
Z_FLOOR_IN = -DRAFT + WALL  # top of the floor plate, m
Z_CEILING = Z_FLOOR_IN + DUCT_HEIGHT  # underside of the buoyancy block (duct ceiling), m
# The duct's bend: the inner chamfer, parallel to the outer one, a wall thickness inside.
Z_BEND_IN = -DRAFT + CHAMFER + WALL * math.sqrt(2.0) - WALL
X_BEND_IN = X_BOW + CHAMFER + WALL * math.sqrt(2.0) - WALL


def polygon_moments(points):
    """Area, first moments (int x, int z) and int x^2 of a simple polygon [(x, z), ...] (shoelace)."""
    a = mx = mz = ixx = 0.0
    n = len(points)
    for i in range(n):
        x0, z0 = points[i]
        x1, z1 = points[(i + 1) % n]
        cr = x0 * z1 - x1 * z0
        a += cr / 2.0
        mx += (x0 + x1) * cr / 6.0
        mz += (z0 + z1) * cr / 6.0
        ixx += (x0 * x0 + x0 * x1 + x1 * x1) * cr / 12.0
    s = 1.0 if a > 0 else -1.0
    return s * a, s * mx, s * mz, s * ixx


def outer_section(x_stern):
    """The pentagonal side section below the still water level, (x, z) in m."""
    return [(X_BOW, 0.0), (X_BOW, -DRAFT + CHAMFER), (X_BOW + CHAMFER, -DRAFT), (x_stern, -DRAFT), (x_stern, 0.0)]


def cavity_section(x_stern):
    """The water inside the hull below z = 0 (chamber and L-shaped duct), (x, z) in m."""
    return [(X_FRONT_IN, 0.0), (X_FRONT_IN, Z_BEND_IN), (X_BEND_IN, Z_FLOOR_IN), (x_stern, Z_FLOOR_IN),
            (x_stern, Z_CEILING), (X_REAR, Z_CEILING), (X_REAR, 0.0)]


def displaced(x_stern):
    """Displaced volume (m^3) and centre of buoyancy (x_B, z_B) in m: the outer section over the
    full breadth minus the cavity over the inside breadth."""
    a_o, mx_o, mz_o, _ = polygon_moments(outer_section(x_stern))
    a_c, mx_c, mz_c, _ = polygon_moments(cavity_section(x_stern))
    v = BREADTH * a_o - INNER * a_c
    return v, (BREADTH * mx_o - INNER * mx_c) / v, (BREADTH * mz_o - INNER * mz_c) / v


def solve_stern():
    """The stern x (m) for which the displaced volume is MASS / RHO (bisection)."""
    lo, hi = X_REAR + 0.05, X_REAR + 2.0
    target = MASS / RHO
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if displaced(mid)[0] < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def hydrostatics(x_stern):
    """Closed-form hydrostatics about the origin (SI units); returns (C 4x4, properties dict).

    Waterplane of the hull: the outer rectangle minus the chamber opening (PHYSICS section 3).
    Pitch: rho g int x^2 dS + rho g V z_B - m g z_G; heave-pitch: -rho g int x dS (positive pitch
    moves +x points down).  Piston: rho g S_w.
    """
    v, x_b, z_b = displaced(x_stern)
    length = x_stern - X_BOW
    s_wp = length * BREADTH - CHAMBER_LENGTH * INNER
    mx_wp = BREADTH * (x_stern**2 - X_BOW**2) / 2.0 - INNER * (X_REAR**2 - X_FRONT_IN**2) / 2.0
    ixx_wp = BREADTH * (x_stern**3 - X_BOW**3) / 3.0 - INNER * (X_REAR**3 - X_FRONT_IN**3) / 3.0
    iyy_wp = length * BREADTH**3 / 12.0 - CHAMBER_LENGTH * INNER**3 / 12.0  # roll, about the centreline
    s_w = CHAMBER_LENGTH * INNER
    mass = RHO * v
    x_f = mx_wp / s_wp
    c = np.zeros((4, 4))
    c[1, 1] = RHO * G * s_wp
    c[1, 2] = c[2, 1] = -RHO * G * mx_wp
    c[2, 2] = RHO * G * ixx_wp + RHO * G * v * z_b - mass * G * Z_COG
    c[3, 3] = RHO * G * s_w
    gm_pitch = (ixx_wp - s_wp * x_f**2) / v + z_b - Z_COG  # about the centre of flotation
    gm_roll = iyy_wp / v + z_b - Z_COG
    height = DRAFT + DECK_HEIGHT
    k_pitch = math.sqrt((length**2 + height**2) / 12.0)
    props = dict(volume_m3=v, mass_kg=mass, x_b_m=x_b, z_b_m=z_b, length_m=length, waterplane_m2=s_wp,
                 x_flotation_m=x_f, gm_pitch_m=gm_pitch, gm_roll_m=gm_roll, s_w_m2=s_w,
                 x_c_m=0.5 * (X_FRONT_IN + X_REAR), air_volume_m3=s_w * ROOF_HEIGHT,
                 radius_of_gyration_m=k_pitch, pitch_inertia_kg_m2=mass * k_pitch**2)
    return c, props


# ---------------------------------------------------------------- meshing
def quad_patch(corners, normal, size):
    """Bilinear grid of quads on the planar quadrilateral `corners` [p0, p1, p2, p3] (3D points in
    order around it), about `size` m per panel, oriented so that the face normals point along
    `normal` (out of the solid, into the fluid)."""
    p = [np.asarray(c, dtype=float) for c in corners]
    nu = max(1, math.ceil(max(np.linalg.norm(p[1] - p[0]), np.linalg.norm(p[2] - p[3])) / size))
    nv = max(1, math.ceil(max(np.linalg.norm(p[3] - p[0]), np.linalg.norm(p[2] - p[1])) / size))
    verts = []
    for j in range(nv + 1):
        v = j / nv
        for i in range(nu + 1):
            u = i / nu
            verts.append((1 - u) * (1 - v) * p[0] + u * (1 - v) * p[1] + u * v * p[2] + (1 - u) * v * p[3])
    faces = []
    for j in range(nv):
        for i in range(nu):
            a = j * (nu + 1) + i
            faces.append([a, a + 1, a + nu + 2, a + nu + 1])
    n = np.cross(p[1] - p[0], p[3] - p[0])
    if np.dot(n, normal) < 0:
        faces = [f[::-1] for f in faces]
    return np.array(verts), np.array(faces)


def section_patches(x_stern):
    """The wetted surface of the hull as planar quadrilaterals with their fluid-side normals.

    Each entry: ([4 corners (x, y, z)], normal).  y-symmetric pairs are listed with both signs.
    """
    yb, yi = BREADTH / 2.0, INNER / 2.0
    zt = -PISTON_DEPTH  # the chamber's inner walls end at the disc
    zk = -DRAFT + CHAMFER
    xk = X_BOW + CHAMFER
    r2 = 1.0 / math.sqrt(2.0)
    pats = [
        # outer surface, full breadth
        ([(X_BOW, -yb, 0.0), (X_BOW, yb, 0.0), (X_BOW, yb, zk), (X_BOW, -yb, zk)], (-1, 0, 0)),
        ([(X_BOW, -yb, zk), (X_BOW, yb, zk), (xk, yb, -DRAFT), (xk, -yb, -DRAFT)], (-r2, 0, -r2)),
        ([(xk, -yb, -DRAFT), (xk, yb, -DRAFT), (x_stern, yb, -DRAFT), (x_stern, -yb, -DRAFT)], (0, 0, -1)),
        # stern: floor end and buoyancy block end over the full breadth, side-wall ends at the mouth
        ([(x_stern, -yb, -DRAFT), (x_stern, yb, -DRAFT), (x_stern, yb, Z_FLOOR_IN), (x_stern, -yb, Z_FLOOR_IN)], (1, 0, 0)),
        ([(x_stern, -yb, Z_CEILING), (x_stern, yb, Z_CEILING), (x_stern, yb, 0.0), (x_stern, -yb, 0.0)], (1, 0, 0)),
        # inside the cavity, inside breadth
        ([(X_FRONT_IN, -yi, zt), (X_FRONT_IN, yi, zt), (X_FRONT_IN, yi, Z_BEND_IN), (X_FRONT_IN, -yi, Z_BEND_IN)], (1, 0, 0)),
        ([(X_FRONT_IN, -yi, Z_BEND_IN), (X_FRONT_IN, yi, Z_BEND_IN), (X_BEND_IN, yi, Z_FLOOR_IN), (X_BEND_IN, -yi, Z_FLOOR_IN)], (r2, 0, r2)),
        ([(X_BEND_IN, -yi, Z_FLOOR_IN), (X_BEND_IN, yi, Z_FLOOR_IN), (x_stern, yi, Z_FLOOR_IN), (x_stern, -yi, Z_FLOOR_IN)], (0, 0, 1)),
        ([(X_REAR, -yi, Z_CEILING), (X_REAR, yi, Z_CEILING), (x_stern, yi, Z_CEILING), (x_stern, -yi, Z_CEILING)], (0, 0, -1)),
        ([(X_REAR, -yi, zt), (X_REAR, yi, zt), (X_REAR, yi, Z_CEILING), (X_REAR, -yi, Z_CEILING)], (-1, 0, 0)),
    ]
    for s in (1.0, -1.0):
        # side-wall ends at the duct mouth
        pats.append(([(x_stern, s * yi, Z_FLOOR_IN), (x_stern, s * yb, Z_FLOOR_IN), (x_stern, s * yb, Z_CEILING),
                      (x_stern, s * yi, Z_CEILING)], (1, 0, 0)))
        # outer side faces: the pentagon as a quadrilateral at the bow and a rectangle aft of it
        pats.append(([(X_BOW, s * yb, 0.0), (X_BOW, s * yb, zk), (xk, s * yb, -DRAFT), (xk, s * yb, 0.0)], (0, s, 0)))
        pats.append(([(xk, s * yb, 0.0), (xk, s * yb, -DRAFT), (x_stern, s * yb, -DRAFT), (x_stern, s * yb, 0.0)], (0, s, 0)))
        # inner side faces (the cavity's L-shaped section), normals into the cavity
        pats.append(([(X_FRONT_IN, s * yi, zt), (X_FRONT_IN, s * yi, Z_CEILING), (X_REAR, s * yi, Z_CEILING),
                      (X_REAR, s * yi, zt)], (0, -s, 0)))
        pats.append(([(X_FRONT_IN, s * yi, Z_CEILING), (X_FRONT_IN, s * yi, Z_BEND_IN), (X_BEND_IN, s * yi, Z_FLOOR_IN),
                      (X_BEND_IN, s * yi, Z_CEILING)], (0, -s, 0)))
        pats.append(([(X_BEND_IN, s * yi, Z_CEILING), (X_BEND_IN, s * yi, Z_FLOOR_IN), (x_stern, s * yi, Z_FLOOR_IN),
                      (x_stern, s * yi, Z_CEILING)], (0, -s, 0)))
    return pats


def mesh_from_patches(patches, size, name):
    verts, faces, offset = [], [], 0
    for corners, normal in patches:
        v, f = quad_patch(corners, np.asarray(normal, dtype=float), size)
        verts.append(v)
        faces.append(f + offset)
        offset += len(v)
    return cpt.Mesh(vertices=np.vstack(verts), faces=np.vstack(faces), name=name)


def lid_patches(x_stern):
    """The hull's waterplane (the outer rectangle minus the chamber opening) as a lid LID_DEPTH
    below the still water level: the interior surface on which Capytaine removes the irregular
    frequencies (the first, the buoyancy block's interior sloshing mode, is near 11 rad/s)."""
    yb, yi = BREADTH / 2.0, INNER / 2.0
    z = -LID_DEPTH
    down = (0, 0, -1)
    pats = [([(X_BOW, -yb, z), (X_FRONT_IN, -yb, z), (X_FRONT_IN, yb, z), (X_BOW, yb, z)], down),
            ([(X_REAR, -yb, z), (x_stern, -yb, z), (x_stern, yb, z), (X_REAR, yb, z)], down)]
    for s in (1.0, -1.0):
        pats.append(([(X_FRONT_IN, s * yi, z), (X_REAR, s * yi, z), (X_REAR, s * yb, z), (X_FRONT_IN, s * yb, z)], down))
    # The chamber opening too: the piston disc (PISTON_DEPTH, normal down) closes the cavity, so the
    # layer above it is inside the body, and its free surface carries interior modes like the rest.
    pats.append(([(X_FRONT_IN, -yi, z), (X_REAR, -yi, z), (X_REAR, yi, z), (X_FRONT_IN, yi, z)], down))
    return pats


def build_bodies(x_stern, size, lid=False):
    """Hull (surge, heave, pitch), piston disc and the two joined; `lid` adds the hull's lid."""
    hull_mesh = mesh_from_patches(section_patches(x_stern), size, "hull")
    hull = cpt.FloatingBody(
        mesh=hull_mesh,
        lid_mesh=mesh_from_patches(lid_patches(x_stern), size, "lid") if lid else None,
        dofs=cpt.rigid_body_dofs(only=["Surge", "Heave", "Pitch"], rotation_center=(0, 0, 0)),
        name="hull",
    )
    yi = INNER / 2.0
    zt = -PISTON_DEPTH
    disc = [([(X_FRONT_IN, -yi, zt), (X_REAR, -yi, zt), (X_REAR, yi, zt), (X_FRONT_IN, yi, zt)], (0, 0, -1))]
    piston = cpt.FloatingBody(
        mesh=mesh_from_patches(disc, size, "piston"),
        dofs={"Heave": cpt.bodies.dofs.TranslationDof(direction=(0, 0, 1))},
        name="piston",
    )
    return hull, piston, cpt.Multibody([hull, piston], name="bbdb")


def table_frequencies(quick):
    """omega (rad/s): from 0.5 rad/s (kh = 0.139, next to the seed's low end; see `solve`), every 0.1 rad/s over the CWR band
    (T = 0.8-2.0 s is omega = 3.1-7.9 rad/s; the peak region T = 1.1-1.5 s steps by 0.02-0.04 s),
    and on past kh = 6 (8.86 rad/s in 0.75 m)."""
    if quick:
        return np.array([0.5, 2.0, 5.0, 9.0])
    low = [0.5, 0.6, 0.8, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0]
    band = [round(3.1 + 0.1 * i, 10) for i in range(50)]  # 3.1 .. 8.0
    high = [8.25, 8.5, 8.75, 9.0]
    return np.array(low + band + high)


def extension_frequencies():
    """omega (rad/s) of the table's continuation above 9 rad/s (`--extend`), where B(surge) is still
    at its peak: every 0.25 rad/s to 12 rad/s, then by 0.5 to 16 and by 1 to 20 rad/s (the 2.2 cm
    panels give 7 per wavelength there), and the rows recomputed to check the continuation's
    method against the table (OVERLAP)."""
    fine = [round(9.5 + 0.5 * i, 10) for i in range(6)]  # 9.5 .. 12
    coarse = [13.0, 14.0, 15.0, 16.0, 18.0, 20.0]
    return np.array(fine + coarse)


OVERLAP = [3.0, 6.0, 9.0]  # table rows recomputed by `--extend` with the lid, rad/s


def wavenumber(omega):
    """Propagating root of omega^2 = g k tanh(k h) (Newton from the deep/shallow blend)."""
    k = max(omega**2 / G, omega / math.sqrt(G * DEPTH))
    for _ in range(100):
        f = G * k * math.tanh(k * DEPTH) - omega**2
        df = G * math.tanh(k * DEPTH) + G * k * DEPTH / math.cosh(k * DEPTH) ** 2
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def group_velocity(omega, k):
    return omega / (2 * k) * (1 + 2 * k * DEPTH / math.sinh(2 * k * DEPTH))


def checks(ds, dofs, omegas, betas):
    """Per frequency: max reciprocity error of A and B, and the Haskind ratio per dof."""
    out = []
    for w in omegas:
        a = ds["added_mass"].sel(omega=w).sel(radiating_dof=dofs, influenced_dof=dofs).values
        b = ds["radiation_damping"].sel(omega=w).sel(radiating_dof=dofs, influenced_dof=dofs).values
        rec = {}
        for label, m in (("A", a), ("B", b)):
            worst = 0.0
            for i in range(4):
                for j in range(i + 1, 4):
                    scale = math.sqrt(abs(m[i, i] * m[j, j]))
                    if scale > 0:
                        worst = max(worst, abs(m[i, j] - m[j, i]) / scale)
            rec[label] = worst
        k = wavenumber(w)
        cg = group_velocity(w, k)
        x = ds["excitation_force"].sel(omega=w).sel(influenced_dof=dofs).transpose("wave_direction", "influenced_dof").values
        x2 = np.abs(x) ** 2  # (n_beta over 0..pi, dof)
        # mirror to (pi, 2 pi): |X(2 pi - beta)| = |X(beta)| for a hull symmetric in y; trapezoid on the circle
        dbeta = betas[1] - betas[0]
        integral = dbeta * (2.0 * x2[1:-1].sum(axis=0) + x2[0] + x2[-1])
        b_haskind = k / (8 * math.pi * RHO * G * cg) * integral
        ratio = [b[j, j] / b_haskind[j] if b_haskind[j] > 0 else float("nan") for j in range(4)]
        out.append((w, k * DEPTH, rec["A"], rec["B"], ratio))
    return out


def solve(test_matrix, body):
    """Capytaine's direct method (PHYSICS section 10) with its default Delhommeau Green function.

    The table starts at 0.5 rad/s (kh = 0.139), not the seed's 0.4 rad/s (kh = 0.111; the seed's
    "kh = 0.13" is 0.47 rad/s in 0.75 m): Capytaine 3.0's finite-depth Delhommeau refuses
    kh <= 0.133 (its Prony decomposition fails), and FinGreen3D, its other finite-depth Green
    function, failed the checks with this mesh (B reciprocity 54 %, piston Haskind 11 % at
    0.4 rad/s; 38 % and 15 % at 1.0 rad/s, where Delhommeau passes to 1-2 %).
    """
    solver = cpt.BEMSolver(method="direct")
    return solver.fill_dataset(test_matrix, body, progress_bar=False, hydrostatics=False)


def solve_frequencies(omegas, body, betas, cache):
    """solve() one frequency at a time, each dataset pickled into the directory `cache` (if given)
    and read back on a rerun: the continuation takes minutes per frequency on a loaded machine."""
    import pickle
    parts = []
    for w in omegas:
        path = os.path.join(cache, f"omega_{w:.4f}.pickle") if cache else None
        if path and os.path.exists(path):
            with open(path, "rb") as f:
                parts.append(pickle.load(f))
            continue
        started = datetime.datetime.now()
        test_matrix = xr.Dataset(coords={
            "omega": [w], "wave_direction": betas, "radiating_dof": list(body.dofs),
            "water_depth": [DEPTH], "rho": [RHO], "g": [G],
        })
        ds = solve(test_matrix, body)
        print(f"omega = {w} rad/s solved in {(datetime.datetime.now() - started).total_seconds():.0f} s", file=sys.stderr)
        if path:
            os.makedirs(cache, exist_ok=True)
            with open(path + ".part", "wb") as f:
                pickle.dump(ds, f)
            os.replace(path + ".part", path)
        parts.append(ds)
    return xr.concat(parts, dim="omega")


def read_table(path):
    """(header lines before the CSV header row, data rows as tuples of strings) of an owc table."""
    header, rows, seen = [], [], False
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not seen:
                if line.startswith("quantity,"):
                    seen = True
                else:
                    header.append(line)
                continue
            if line and not line.startswith("#"):
                rows.append(tuple(line.split(",")))
    return header, rows


def table_matrices(rows, omega):
    """A, B (4x4, owc's [force dof, motion dof]) and X (4, towards +x) of a table at one frequency."""
    index = {d: k for k, d in enumerate(DOF_NAMES)}
    a, b, x = np.zeros((4, 4)), np.zeros((4, 4)), np.zeros(4, complex)
    for q, w, di, dj, re, im in rows:
        if w == "" or abs(float(w) - omega) > 1e-9:
            continue
        if q == "added_mass":
            a[index[di], index[dj]] = float(re)
        elif q == "radiation_damping":
            b[index[di], index[dj]] = float(re)
        elif q == "excitation":
            x[index[di]] = complex(float(re), float(im))
    return a, b, x


def overlap_differences(ds, names, rows, omegas):
    """Per recomputed frequency: max |dM_ij| / sqrt(M_ii M_jj) of A and B and max |dX_i| / |X_i|
    (towards +x) between the recomputation and the table's row."""
    new_rows = table_rows(ds, names, omegas, np.zeros((4, 4)))
    out = []
    for w in omegas:
        a0, b0, x0 = table_matrices(rows, w)
        a1, b1, x1 = table_matrices([tuple(str(v) for v in r) for r in new_rows], w)
        def scaled(m0, m1):
            return max(abs(m1[i, j] - m0[i, j]) / math.sqrt(abs(m0[i, i] * m0[j, j]))
                       for i in range(4) for j in range(4) if m0[i, i] * m0[j, j] != 0)
        dx = max(abs(x1[i] - x0[i]) / abs(x0[i]) for i in range(4) if abs(x0[i]) > 0)
        out.append((w, scaled(a0, a1), scaled(b0, b1), dx))
    return out


def extend(args):
    """`--extend`: the table continued above its top frequency (extension_frequencies) with the same
    mesh and solver and a lid on the hull's waterplane (irregular frequencies start near 11 rad/s),
    the OVERLAP rows recomputed the same way to show the continuation agrees with the table, and
    the new rows appended; the header states both."""
    header, rows = read_table(args.output)
    old_top = max(float(r[1]) for r in rows if r[1] != "")
    omegas = np.array([w for w in extension_frequencies() if w > old_top + 1e-9])
    x_stern = solve_stern()
    c, _ = hydrostatics(x_stern)
    size = args.panel_size or 0.022
    hull, piston, bbdb = build_bodies(x_stern, size, lid=True)
    n_panels = hull.mesh.nb_faces + piston.mesh.nb_faces
    n_lid = hull.lid_mesh.nb_faces
    print(f"{n_panels} panels and a {n_lid}-panel lid; overlap {OVERLAP}, {len(omegas)} new frequencies "
          f"{omegas[0]}-{omegas[-1]} rad/s", file=sys.stderr)
    betas = np.linspace(0.0, math.pi, N_HEADINGS)
    names = {"hull__Surge": "surge", "hull__Heave": "heave", "hull__Pitch": "pitch", "piston__Heave": "piston"}
    overlap = overlap_differences(solve_frequencies(OVERLAP, bbdb, betas, args.cache), names, rows, OVERLAP)
    print("overlap omega_rad_s  dA  dB  dX (scaled, see overlap_differences)", file=sys.stderr)
    for w, da, db, dx in overlap:
        print(f"{w:6.3f} {da:8.4f} {db:8.4f} {dx:8.4f}", file=sys.stderr)
    ds = solve_frequencies(list(omegas), bbdb, betas, args.cache)
    dofs = list(names)
    check_rows = checks(ds, dofs, omegas, betas)
    print("omega_rad_s  kh  recipA  recipB  B/B_haskind(surge heave pitch piston)", file=sys.stderr)
    for w, kh, ra, rb, ratio in check_rows:
        print(f"{w:6.3f} {kh:6.3f} {ra:8.4f} {rb:8.4f}  " + " ".join(f"{r:7.4f}" for r in ratio), file=sys.stderr)
    worst_a = max(r[2] for r in check_rows)
    worst_b = max(r[3] for r in check_rows)
    worst_h = [max(abs(r[4][j] - 1.0) for r in check_rows) for j in range(4)]
    new_rows = table_rows(ds, names, omegas, np.zeros((4, 4)))
    band_rows = [r for r in rows if r[0] != "hydrostatic_stiffness"]
    stiffness_rows = [r for r in rows if r[0] == "hydrostatic_stiffness"]
    keys = [line for line in header if line.startswith("# water_") or line.startswith("# gravity_")]
    notes = [line for line in header if line not in keys]
    with open(args.output, "w") as f:
        for line in notes:
            f.write(line + "\n")
        f.write(f"# extension = {len(omegas)} frequencies {omegas[0]}-{omegas[-1]} rad/s by tools/capytaine_bbdb.py --extend, "
                f"{datetime.date.today()}: the same {n_panels} panels and solver with a {n_lid}-panel lid {LID_DEPTH} m below "
                f"the water on the hull's waterplane (irregular frequencies from 11 rad/s); the rows at "
                + ", ".join(f"{w}" for w in OVERLAP) + " rad/s recomputed so, max scaled differences from the rows above "
                + "; ".join(f"{w} rad/s: A {da:.4f}, B {db:.4f}, X {dx:.4f}" for w, da, db, dx in overlap) + "\n")
        f.write(f"# extension_checks = reciprocity A {worst_a:.4f}, B {worst_b:.4f}; Haskind 3D max |B_jj/B_jj_haskind - 1|: "
                f"surge {worst_h[0]:.4f}, heave {worst_h[1]:.4f}, pitch {worst_h[2]:.4f}, piston {worst_h[3]:.4f}\n")
        for line in keys:
            f.write(line + "\n")
        f.write("quantity,omega_rad_s,dof_i,dof_j,real,imag\n")
        for r in band_rows:
            f.write(",".join(r) + "\n")
        for q, w, di, dj, re, im in new_rows:
            f.write(f"{q},{float(w)!r},{di},{dj},{float(re)!r},{float(im)!r}\n")
        for r in stiffness_rows:
            f.write(",".join(r) + "\n")
    print(f"wrote {args.output}: {len(omegas)} frequencies appended", file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output", default="cases/bbdb_basin_hydro.csv")
    parser.add_argument("--quick", action="store_true", help="coarse mesh, 4 frequencies (to test the script)")
    parser.add_argument("--panel-size", type=float, default=None, help="panel edge, m (default 0.022; quick 0.06)")
    parser.add_argument("--extend", action="store_true",
                        help="continue the table at --output above its top frequency (see `extend`)")
    parser.add_argument("--cache", default=None, help="directory for the per-frequency datasets of --extend (reruns reuse them)")
    args = parser.parse_args()
    if args.extend:
        extend(args)
        return

    x_stern = solve_stern()
    c, props = hydrostatics(x_stern)
    size = args.panel_size or (0.06 if args.quick else 0.022)
    omegas = table_frequencies(args.quick)
    hull, piston, bbdb = build_bodies(x_stern, size)
    n_panels = hull.mesh.nb_faces + piston.mesh.nb_faces
    print(f"stern x = {x_stern:.6f} m; " + ", ".join(f"{k} = {v:.6g}" for k, v in props.items()), file=sys.stderr)
    print(f"{n_panels} panels ({hull.mesh.nb_faces} hull, {piston.mesh.nb_faces} piston), "
          f"{len(omegas)} frequencies", file=sys.stderr)
    assert props["gm_pitch_m"] > 0 and props["gm_roll_m"] > 0, "the chosen hull must float stably"

    betas = np.linspace(0.0, math.pi, N_HEADINGS)
    test_matrix = xr.Dataset(coords={
        "omega": omegas,
        "wave_direction": betas,
        "radiating_dof": list(bbdb.dofs),
        "water_depth": [DEPTH],
        "rho": [RHO],
        "g": [G],
    })
    ds = solve(test_matrix, bbdb)

    names = {"hull__Surge": "surge", "hull__Heave": "heave", "hull__Pitch": "pitch", "piston__Heave": "piston"}
    dofs = list(names)
    check_rows = checks(ds, dofs, omegas, betas)
    print("omega_rad_s  kh  recipA  recipB  B/B_haskind(surge heave pitch piston)", file=sys.stderr)
    for w, kh, ra, rb, ratio in check_rows:
        print(f"{w:6.3f} {kh:6.3f} {ra:8.4f} {rb:8.4f}  " + " ".join(f"{r:7.4f}" for r in ratio), file=sys.stderr)
    worst_a = max(r[2] for r in check_rows)
    worst_b = max(r[3] for r in check_rows)
    worst_h = [max(abs(r[4][j] - 1.0) for r in check_rows) for j in range(4)]

    rows = table_rows(ds, names, omegas, c)

    p = props
    with open(args.output, "w") as f:
        f.write("# owc hydrodynamic table, format 1\n")
        f.write(f"# source = Capytaine {cpt.__version__}, method=direct, {n_panels} panels, {len(omegas)} frequencies, "
                f"tools/capytaine_bbdb.py, {datetime.date.today()}\n")
        f.write(f"# geometry = pentagonal BBDB (dimensions chosen by tools/capytaine_bbdb.py; the seed gives mass and depth): "
                f"breadth {BREADTH} m, length {p['length_m']:.4f} m (bow x={X_BOW} m, stern x={x_stern:.4f} m), draft {DRAFT} m, "
                f"walls {WALL} m, bow chamfer {CHAMFER} m at 45 deg, chamber {CHAMBER_LENGTH} x {INNER} m, duct height {DUCT_HEIGHT} m "
                f"opening at +x; piston disc at z=-{PISTON_DEPTH} m\n")
        f.write(f"# hydrostatics = displacement {p['volume_m3']:.6f} m3 ({p['mass_kg']:.4f} kg); centre of buoyancy "
                f"x_B={p['x_b_m']:.5f} m z_B={p['z_b_m']:.5f} m; waterplane {p['waterplane_m2']:.5f} m2 (chamber excluded); "
                f"z_G={Z_COG} m; GM pitch {p['gm_pitch_m']:.4f} m, GM roll {p['gm_roll_m']:.4f} m; S_w={p['s_w_m2']:.5f} m2 "
                f"x_c={p['x_c_m']:.4f} m\n")
        # The weight term C(pitch, pitch) holds and the displacement, as owc checks them (docs/HYDRO_TABLE.md).
        f.write(f"# hydrostatics_gravity = included\n# hydrostatics_mass_kg = {p['mass_kg']!r}\n"
                f"# hydrostatics_centre_of_gravity_z_m = {Z_COG!r}\n# displacement_m3 = {p['volume_m3']!r}\n")
        f.write(f"# checks = reciprocity max |M_ij-M_ji|/sqrt(M_ii M_jj) over all frequencies: A {worst_a:.4f}, B {worst_b:.4f}; "
                f"Haskind 3D max |B_jj/B_jj_haskind - 1|: surge {worst_h[0]:.4f}, heave {worst_h[1]:.4f}, "
                f"pitch {worst_h[2]:.4f}, piston {worst_h[3]:.4f} ({N_HEADINGS} headings 0..180 deg, mirrored)\n")
        f.write(f"# water_depth_m = {DEPTH}\n")
        f.write(f"# water_density_kg_m3 = {RHO}\n")
        f.write(f"# gravity_m_s2 = {G}\n")
        f.write("quantity,omega_rad_s,dof_i,dof_j,real,imag\n")
        for q, w, di, dj, re, im in rows:
            wtxt = "" if w == "" else repr(float(w))
            f.write(f"{q},{wtxt},{di},{dj},{float(re)!r},{float(im)!r}\n")
    print(f"wrote {args.output}: {len(omegas)} frequencies, {n_panels} panels", file=sys.stderr)


if __name__ == "__main__":
    main()
