#!/usr/bin/python3
"""The plant's sea water against TEOS-10 as Debian's python3-gsw computes it.

usage: water_oracle.py WATER_EVAL SOURCE_DIR

1. density: plant_sw_rho against gsw.rho over 0-1000 dbar, -2-30 degC,
   30-40 g/kg: within 0.005 kg/m^3;
2. Reference-Composition Salinity against gsw.SR_from_SP;
   in-situ temperature plant_sw_t_from_ct against gsw.t_from_CT, and
   plant_sw_ct_from_t against gsw.CT_from_t, over 0-42 g/kg, -2-40 degC,
   0-5000 dbar and the lake's points: within 1e-9 K;
3. each shipped profile's column: density against gsw.rho at the column's own
   CT, SA and pressure, and the pressure against an independent integral of
   gsw.rho g over depth (0.1 m steps);
4. the buoyancy budget of the HUG at 200 m in the lake's thermocline (the
   HUG is trimmed for fresh water): the
   change of net buoyancy from the surface, split into the water's density,
   the hull's compression and its thermal contraction, by hand (here), equal
   to the plant's.
"""
import re
import subprocess
import sys

import gsw
import numpy as np

EVAL, SRC = sys.argv[1], sys.argv[2]
G = 9.80665  # the plant's standard gravity (plant_env_default)
fails = []


def run(*args, stdin=None):
    r = subprocess.run([EVAL, *args], input=stdin, capture_output=True, text=True, check=False)
    if r.returncode != 0:
        sys.exit(f"water_eval {' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def check(name, ok, detail):
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
    if not ok:
        fails.append(name)


# 1. density over the range of the issue
SA, CT, P = np.meshgrid(np.arange(30.0, 40.01, 1.25), np.arange(-2.0, 30.01, 2.0),
                        np.arange(0.0, 1000.01, 50.0), indexing="ij")
SA, CT, P = SA.ravel(), CT.ravel(), P.ravel()
lines = "".join(f"{a:.6f} {c:.6f} {p:.6f}\n" for a, c, p in zip(SA, CT, P))
mine = np.array([float(x) for x in run("rho", stdin=lines).split()])
ref = gsw.rho(SA, CT, P)
d = np.abs(mine - ref)
k = int(np.argmax(d))
check("rho", d.max() < 0.005,
      f"{len(ref)} points, max |plant - gsw.rho| = {d.max():.3e} kg/m^3 "
      f"(at SA {SA[k]}, CT {CT[k]}, p {P[k]} dbar); tolerance 0.005")

# 2. practical -> reference salinity
SP = np.arange(0.0, 42.01, 0.5)
mine = np.array([float(x) for x in run("sr", stdin="".join(f"{s}\n" for s in SP)).split()])
d = np.abs(mine - gsw.SR_from_SP(SP))
check("SR_from_SP", d.max() < 1e-9, f"max |plant - gsw.SR_from_SP| = {d.max():.3e} g/kg")

# in-situ <-> Conservative Temperature over the oceanographic range, and
# the lake's fresh water (0.2 g/kg, 5-23 degC, to 300 dbar)
SA, CT, P = np.meshgrid(np.arange(0.0, 42.01, 3.0), np.arange(-2.0, 40.01, 2.0),
                        np.arange(0.0, 5000.01, 250.0), indexing="ij")
LSA, LCT, LP = np.meshgrid([0.2, 0.21], np.arange(5.0, 23.01, 0.5), np.arange(0.0, 300.01, 10.0),
                           indexing="ij")
SA, CT, P = (np.concatenate([a.ravel(), b.ravel()]) for a, b in ((SA, LSA), (CT, LCT), (P, LP)))


def temperatures(cmd, sa, temp, p):
    text = "".join(f"{a!r} {c!r} {q!r}\n" for a, c, q in zip(sa, temp, p))
    return np.array([float(x) for x in run(cmd, stdin=text).split()])


for cmd, temp, fn, name in (("t", CT, gsw.t_from_CT, "t_from_CT"),
                            ("ct", gsw.t_from_CT(SA, CT, P), gsw.CT_from_t, "CT_from_t")):
    mine = temperatures(cmd, SA, temp, P)
    d = np.abs(mine - fn(SA, temp, P))
    k = int(np.argmax(d))
    check(name, d.max() < 1e-9,
          f"{len(d)} points, max |plant - gsw.{name}| = {d.max():.3e} K "
          f"(at SA {SA[k]}, T {temp[k]:.4f}, p {P[k]} dbar); tolerance 1e-9 K")

VEH = f"{SRC}/fixtures/vehicles/hug200.yaml"


def read_csv(path):
    rows, cols = [], None
    for ln in open(path):
        if ln.startswith("#") or not ln.strip():
            continue
        if cols is None:
            cols = [c.strip() for c in ln.split(",")]
            continue
        rows.append([float(x) for x in ln.split(",")])
    return cols, np.array(rows)


def profile(path):
    cols, a = read_csv(path)
    z = a[:, cols.index("depth_m")]
    if "absolute_salinity_g_kg" in cols:
        sa = a[:, cols.index("absolute_salinity_g_kg")]
    else:
        sa = gsw.SR_from_SP(a[:, cols.index("practical_salinity")])
    if "conservative_temperature_degC" in cols:
        return z, a[:, cols.index("conservative_temperature_degC")], sa
    # in-situ (no position): CT at the pressure of the column's weight
    t = a[:, cols.index("in_situ_temperature_degC")]
    ct, p = t.copy(), np.zeros_like(t)
    for i in range(len(z)):
        for _ in range(4):
            rho = gsw.rho(sa[: i + 1], ct[: i + 1], p[: i + 1] * 1e-4)
            dz = np.diff(np.concatenate([[0.0], z[: i + 1]]))
            prev = np.concatenate([[rho[0]], rho[:-1]])
            p[i] = np.sum(0.5 * G * (prev + rho) * dz)
            ct[i] = gsw.CT_from_t(sa[i], t[i], p[i] * 1e-4)
    return z, ct, sa


def column_by_hand(path, zmax=1000.0, dz=0.1):
    """Pressure by integrating gsw.rho g over depth, independent of the plant."""
    z0, ct0, sa0 = profile(path)
    zs = np.arange(0.0, zmax + dz / 2, dz)
    ct, sa = np.interp(zs, z0, ct0), np.interp(zs, z0, sa0)
    p = np.zeros_like(zs)
    rho = np.zeros_like(zs)
    rho[0] = gsw.rho(sa[0], ct[0], 0.0)
    for i in range(1, len(zs)):
        r = rho[i - 1]
        for _ in range(3):
            r = gsw.rho(sa[i], ct[i], (p[i - 1] + 0.5 * G * dz * (rho[i - 1] + r)) * 1e-4)
        rho[i] = r
        p[i] = p[i - 1] + 0.5 * G * dz * (rho[i - 1] + r)
    return zs, p, rho, ct, sa


for name in ("thermocline-summer.csv", "isothermal-winter.csv", "lake-summer.csv"):
    path = f"{SRC}/fixtures/ocean/{name}"
    out = np.array([[float(x) for x in ln.split()] for ln in run("column", VEH, path).splitlines()])
    z, p, rho, ct, sa = out.T
    d = np.abs(rho - gsw.rho(sa, ct, p * 1e-4))
    check(f"{name} density", d.max() < 0.005,
          f"max |plant - gsw.rho(SA, CT, p)| = {d.max():.3e} kg/m^3 over 0-1000 m")
    cols, a = read_csv(path)
    if "in_situ_temperature_degC" in cols:
        z0, t0 = a[:, cols.index("depth_m")], a[:, cols.index("in_situ_temperature_degC")]
        on = [k for k, zz in enumerate(z) if zz in z0]
        t_plant = gsw.t_from_CT(sa[on], ct[on], p[on] * 1e-4)
        d = np.abs(t_plant - t0[np.isin(z0, z[on])])
        check(f"{name} in-situ", d.max() < 1e-6,
              f"max |gsw.t_from_CT(plant's SA, CT, p) - the file's t| = {d.max():.3e} K at "
              f"{len(on)} rows; surface CT {ct[0]:.6f} degC, density {rho[0]:.4f} kg/m^3")
    zs, ph, _, _, _ = column_by_hand(path)
    ph_at = np.interp(z, zs, ph)
    dp = np.abs(p - ph_at)
    check(f"{name} pressure", dp.max() < 20.0,
          f"max |plant - integral of gsw.rho g dz| = {dp.max():.2f} Pa over 0-1000 m "
          f"(p(1000 m) = {p[-1] / 1e4:.3f} dbar); tolerance 20 Pa")

# 4. the buoyancy budget, with the hull of an aluminium pressure hull:
# less compressible than sea water (4.4e-10 1/Pa), aluminium's volumetric
# expansion (3 x 23e-6 1/K), its volume measured at 20 degC
kappa, alpha, tref = 3.0e-10, 6.9e-5, 20.0
path = f"{SRC}/fixtures/ocean/lake-summer.csv"
out = dict(ln.split() for ln in run("budget", VEH, path, "200", repr(kappa), repr(alpha), repr(tref)).splitlines())
V0 = float(out["volume"])
plant = (float(out["net_depth"]) - float(out["net_surface"])) * 1000.0  # g
zs, p, rho, ct, sa = column_by_hand(path)
i1, i2 = int(round(1.0 / 0.1)), int(round(200.0 / 0.1))
dens = (rho[i2] - rho[i1]) * V0 * 1000.0
comp = -(rho[i2] * p[i2] - rho[i1] * p[i1]) * kappa * V0 * 1000.0
therm = (rho[i2] * (ct[i2] - tref) - rho[i1] * (ct[i1] - tref)) * alpha * V0 * 1000.0
hand = dens + comp + therm
print(f"     budget, HUG from 1 m to 200 m in {path.split('/')[-1]} (g of net buoyancy):")
print(f"       water density {dens:+.2f} g (rho {rho[i1]:.4f} -> {rho[i2]:.4f} kg/m^3)")
print(f"       hull compression {comp:+.2f} g (kappa {kappa:.3g} 1/Pa, p {p[i2] / 1e6:.4f} MPa)")
print(f"       hull thermal {therm:+.2f} g (alpha {alpha:.3g} 1/K, CT {ct[i1]:.2f} -> {ct[i2]:.2f} degC)")
print(f"       by hand {hand:+.3f} g, the plant {plant:+.3f} g")
check("budget", abs(hand - plant) < 0.05 and abs(comp) > 1.0 and abs(therm) > 1.0,
      f"|hand - plant| = {abs(hand - plant):.4f} g (tolerance 0.05 g; each hull term must be there)")

sys.exit(1 if fails else 0)
