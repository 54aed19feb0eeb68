#!/usr/bin/env python3
"""The Python module cmgatlas (python/) against the CLI, and the agility file through h5py (issue 35, acceptances 3, 4).

usage: agility_module_test.py CMGATLAS TMP_DIR      (with PYTHONPATH holding the build's python folder)

1. `cmgatlas agility` builds a small model of a spacecraft other than the paper's (HDF5 and its CSV twin);
2. h5py opens the HDF5 file: its format attributes, datasets and their shapes, directions that are the grid's; its
   T_approx_s equals the CSV twin's column (read with Python's csv module);
3. on seeded random attitude pairs the module's times, vectorised and one by one, equal the output of
   `cmgatlas slew-time --model FILE --batch -` to its 9 printed decimals, and so do its axes and angles; on some of
   them and at some grid nodes they equal `slew-time --json` (shortest round-trip numbers) to 1e-12 relative; the CSV
   twin gives the same times; a single quaternion on one side pairs with every row of the other;
4. at every grid node (the axis of a node, the angle of a node) time_for and slew_time give the table's value read by
   h5py, and between two angle nodes a time between theirs (the monotone interpolant); the properties are the
   file's; a bad quaternion, a bad pair of a batch, a bad shape, an angle beyond the table and a missing file raise
   ValueError naming them.
Exits 1 naming every failed check.
"""
import csv
import io
import json
import math
import pathlib
import subprocess
import sys
import time

import h5py
import numpy as np

import cmgatlas

# The other spacecraft of the tests (tests/test_support.h other_spacecraft) on a standard pyramid array.
OTHER_SPACECRAFT = """[spacecraft]
J_kgm2 = [[1.4, 0.1, 0.05], [0.1, 1.1, 0.0], [0.05, 0.0, 0.9]]
hw_Nms = 0.02
gimbal_rate_max_rad_s = 1.0
gimbal_accel_max_rad_s2 = 1.5

[array]
kind = "pyramid"
"""
GRID_STEP_DEG = 15.0
ANGLES_DEG = [0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0]
PAIRS = 2000
SEED = 35
REL_TOL = 1e-12
# slew-time --batch prints 9 decimals (src/agility/slew_batch.h): within half of the last one, and rounding of v * 1e9.
BATCH_TOL = 0.5e-9 + 1e-13
JSON_PAIRS = 12  # pairs (and as many grid nodes) also through `slew-time --json`, one process each
BATCH_HEADER = "q_from_x,q_from_y,q_from_z,q_from_w,q_to_x,q_to_y,q_to_z,q_to_w"

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def text(value):
    """An HDF5 string attribute as str (h5py gives fixed-length strings as bytes)."""
    return value.decode() if isinstance(value, bytes) else str(value)


def scalar(value):
    return np.asarray(value).reshape(-1)[0]


def numbers(values):
    """Comma-separated shortest round-trip numbers, as the CLI reads them."""
    return ",".join(repr(float(v)) for v in values)


def worst_rel(a, b):
    """The largest |a - b| / max(|a|, |b|) over the arrays (0 where both are 0)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.maximum(np.abs(a), np.abs(b))
    diff = np.abs(a - b)
    return float(np.max(np.where(scale > 0, diff / np.where(scale > 0, scale, 1), 0.0))) if a.size else 0.0


def build_model(cli, tmp):
    config = tmp / "other_spacecraft.toml"
    config.write_text(OTHER_SPACECRAFT)
    h5 = tmp / "a.h5"
    for f in (h5, tmp / "a.csv"):
        f.unlink(missing_ok=True)
    angles = f"0:{ANGLES_DEG[-1]:g}:{ANGLES_DEG[1]:g}"
    p = subprocess.run([cli, "agility", "--config", str(config), "--grid", f"latlong:{GRID_STEP_DEG:g}",
                        "--angles-deg", angles, "--out", str(h5)], capture_output=True, text=True, timeout=120)
    if not check(p.returncode == 0, f"cmgatlas agility exited {p.returncode}: {p.stderr.strip()}"):
        raise SystemExit("\n".join(failures))
    return h5, tmp / "a.csv"


def check_file(h5, csv_path):
    """The HDF5 file through h5py and the CSV twin through csv: returns the table (angles, directions, T_approx_s)."""
    nlat, nlon = round(180 / GRID_STEP_DEG) + 1, round(360 / GRID_STEP_DEG)
    D, A = (nlat - 2) * nlon + 2, len(ANGLES_DEG)
    with h5py.File(h5, "r") as f:
        attrs = f.attrs
        check(text(attrs.get("format", "")) == "cmgatlas agility model", f"format attribute {attrs.get('format')!r}")
        check(int(scalar(attrs.get("format_version", 0))) == 1, f"format_version {attrs.get('format_version')!r}")
        check(text(attrs.get("kind", "")) == "approx", f"kind attribute {attrs.get('kind')!r}")
        check(text(attrs.get("grid", "")) == f"latlong:{GRID_STEP_DEG:g}", f"grid attribute {attrs.get('grid')!r}")
        check("hw_Nms = 0.02" in text(attrs.get("scenario_toml", "")), "scenario_toml lacks the spacecraft's hw_Nms")
        shapes = {"angles_deg": (A,), "directions": (D, 3), "latitude_deg": (D,), "longitude_deg": (D,),
                  "area_weights": (D,), "T_approx_s": (A, D)}
        for name, shape in shapes.items():
            if check(name in f, f"dataset {name} missing"):
                check(f[name].shape == shape, f"dataset {name}: shape {f[name].shape}, expected {shape}")
        if failures:
            raise SystemExit("\n".join(failures))
        angles, dirs, T = f["angles_deg"][()], f["directions"][()], f["T_approx_s"][()]
        lat, lon = np.radians(f["latitude_deg"][()]), np.radians(f["longitude_deg"][()])
        scenario = text(attrs["scenario_toml"])
    check(list(angles) == ANGLES_DEG, f"angles_deg {list(angles)}")
    axis = np.column_stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)])
    check(np.allclose(dirs, axis, atol=1e-12), "directions are not the unit axes of latitude_deg, longitude_deg")
    check(np.all(T[0] == 0) and np.all(T[1:] > 0), "T_approx_s: not 0 at angle 0 and > 0 beyond")
    with open(csv_path, newline="") as c:
        rows = list(csv.DictReader(c))
    check(len(rows) == A * D, f"CSV twin: {len(rows)} rows, expected {A * D}")
    if rows and check("T_approx_s" in rows[0], "CSV twin: no T_approx_s column"):
        column = np.array([float(r["T_approx_s"]) for r in rows])
        check(column.shape == T.ravel().shape and np.array_equal(column, T.ravel()),
              "CSV twin's T_approx_s differs from the HDF5 table (angle-major)")
        check([float(r["angle_deg"]) for r in rows[::D]] == ANGLES_DEG, "CSV twin: angle_deg per block of directions")
    return angles, dirs, T, scenario


def random_pairs(rng, n):
    """n pairs of unit quaternions, scalar last: random ones, and a few of no rotation, a sign flip and 180 deg."""
    q_from = rng.normal(size=(n, 4))
    q_to = rng.normal(size=(n, 4))
    q_from /= np.linalg.norm(q_from, axis=1)[:, None]
    q_to /= np.linalg.norm(q_to, axis=1)[:, None]
    q_to[0], q_to[1] = q_from[0], -q_from[1]           # no rotation: T = 0
    q_from[2], q_to[2] = [0, 0, 0, 1], [0, 0.6, 0.8, 0]  # 180 deg about (0, 0.6, 0.8)
    return q_from, q_to


def cli_batch(cli, h5, q_from, q_to):
    lines = [BATCH_HEADER] + [numbers(np.concatenate([a, b])) for a, b in zip(q_from, q_to)]
    p = subprocess.run([cli, "slew-time", "--model", str(h5), "--batch", "-"], input="\n".join(lines) + "\n",
                       capture_output=True, text=True, timeout=120)
    if not check(p.returncode == 0, f"cmgatlas slew-time --batch exited {p.returncode}: {p.stderr.strip()}"):
        return None
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    check(len(rows) == len(q_from), f"slew-time --batch: {len(rows)} rows for {len(q_from)} pairs")
    return np.array([[float(r[k]) for k in ("T_s", "axis_x", "axis_y", "axis_z", "angle_deg")] for r in rows])


def cli_json(cli, h5, args):
    p = subprocess.run([cli, "slew-time", "--model", str(h5), "--json"] + args, capture_output=True, text=True,
                       timeout=60)
    if not check(p.returncode == 0, f"cmgatlas slew-time {' '.join(args)} exited {p.returncode}: {p.stderr.strip()}"):
        return None
    return json.loads(p.stdout)


def check_against_cli(cli, h5, csv_path):
    model, twin = cmgatlas.AgilityModel(str(h5)), cmgatlas.AgilityModel(csv_path)  # a str, and a pathlib.Path
    q_from, q_to = random_pairs(np.random.default_rng(SEED), PAIRS)
    start = time.perf_counter()
    T = model.slew_time(q_from, q_to)
    wall_s = time.perf_counter() - start
    check(isinstance(T, np.ndarray) and T.shape == (PAIRS,), f"vectorised slew_time gave {type(T)} {np.shape(T)}")
    one_by_one = [model.slew_time(list(a), tuple(b)) for a, b in zip(q_from, q_to)]
    check(all(isinstance(t, float) for t in one_by_one), "slew_time of one pair is not a float")
    check(np.array_equal(T, one_by_one), f"vectorised and one-by-one times differ: {worst_rel(T, one_by_one):.3g}")
    check(T[0] == 0 and T[1] == 0 and T[3:].min() > 0, f"no rotation gave {T[:2]}, the others min {T[3:].min()}")
    cli_rows = cli_batch(cli, h5, q_from, q_to)
    slews = [model.slew(a, b) for a, b in zip(q_from, q_to)]
    axes = np.array([s[1] for s in slews])
    check(np.array_equal([s[0] for s in slews], T), "slew()'s T differs from slew_time's")
    check(abs(slews[2][2] - 180) < 1e-9 and np.allclose(axes[2], [0, 0.6, 0.8]), f"180 deg pair: {slews[2]}")
    cli_rows = cli_batch(cli, h5, q_from, q_to)
    if cli_rows is not None and len(cli_rows) == PAIRS:
        module_rows = np.column_stack([T, axes, [s[2] for s in slews]])
        worst = np.max(np.abs(module_rows - cli_rows), axis=0)
        check(np.all(worst <= BATCH_TOL), f"module against slew-time --batch: T, axis, angle differ by {worst}")
    for i in range(3, 3 + JSON_PAIRS):
        j = cli_json(cli, h5, ["--from", numbers(q_from[i]), "--to", numbers(q_to[i])])
        if j is not None:
            want = [j["T_s"], *j["axis"], j["angle_deg"]]
            rel = worst_rel([slews[i][0], *slews[i][1], slews[i][2]], want)
            check(rel <= REL_TOL, f"pair {i}: module against slew-time --json differs by {rel:.3g} relative")
    rel = worst_rel(twin.slew_time(q_from, q_to), T)
    check(rel <= REL_TOL, f"the CSV twin's model differs from the HDF5 file's by {rel:.3g} relative")
    tiled = model.slew_time(np.tile(q_from[5], (50, 1)), q_to[:50])
    check(np.array_equal(model.slew_time(q_from[5], q_to[:50]), tiled), "one q_from, 50 q_to: not the tiled pairs")
    print(f"{PAIRS} pairs vectorised in {wall_s * 1e3:.2f} ms ({PAIRS / wall_s:.3g} pairs/s), max T {T.max():.3f} s")
    return model, twin


def check_nodes(cli, h5, model, angles, dirs, T):
    """Time at every grid node equals the table (and the CLI's at some); between two angle nodes it lies between."""
    at_nodes = np.array([[model.time_for(d, a) for d in dirs] for a in angles])
    rel = worst_rel(at_nodes, T)
    check(rel <= REL_TOL, f"time_for at the grid nodes differs from T_approx_s (h5py) by {rel:.3g} relative")
    for n in range(JSON_PAIRS):
        a, d = 1 + n % (len(angles) - 1), (37 * n) % len(dirs)
        j = cli_json(cli, h5, ["--axis", numbers(dirs[d]), "--angle-deg", numbers([angles[a]])])
        if j is not None:
            check(worst_rel(j["T_s"], T[a, d]) <= REL_TOL and worst_rel(at_nodes[a, d], j["T_s"]) <= REL_TOL,
                  f"node ({angles[a]} deg, direction {d}): slew-time --json {j['T_s']}, table {T[a, d]}")
    # The same nodes as slews from the identity: q = [axis sin(angle / 2), cos(angle / 2)].
    half = np.radians(angles[1:]) / 2
    q_to = np.concatenate([np.column_stack([dirs * math.sin(h), np.full(len(dirs), math.cos(h))]) for h in half])
    T_slew = model.slew_time([0.0, 0.0, 0.0, 1.0], q_to)
    rel = worst_rel(T_slew, T[1:].ravel())
    check(rel <= REL_TOL, f"slew_time from the identity to the grid nodes: T_approx_s differs by {rel:.3g} relative")
    mid = np.sqrt(angles[:-1] * angles[1:])  # strictly inside each interval of angles but the first
    for d in range(0, len(dirs), 7):
        for k in range(1, len(angles) - 1):
            t = model.time_for(dirs[d], mid[k])
            lo, hi = sorted((T[k, d], T[k + 1, d]))
            check(lo <= t <= hi, f"direction {d}: T({mid[k]:.4g} deg) = {t} outside [{lo}, {hi}]")


def raises_value_error(f, *needles):
    try:
        f()
    except ValueError as e:
        return check(all(n in str(e) for n in needles), f"ValueError {str(e)!r} does not name {needles}")
    except Exception as e:  # noqa: BLE001 -- the wrong type is the failure reported
        return check(False, f"{type(e).__name__} {e!r} instead of ValueError naming {needles}")
    return check(False, f"no ValueError (expected one naming {needles})")


def check_properties_and_errors(model, twin, angles, scenario, tmp):
    check(model.kind == "approx" and twin.kind == "approx", f"kind {model.kind!r}, {twin.kind!r}")
    check(model.grid_step_deg == GRID_STEP_DEG, f"grid_step_deg {model.grid_step_deg}")
    check(model.max_angle_deg == angles[-1], f"max_angle_deg {model.max_angle_deg}")
    check(np.array_equal(model.angles_deg, angles), f"angles_deg {model.angles_deg}")
    check(model.scenario_toml == scenario, "scenario_toml differs from the file's attribute")
    for name in ("AgilityModel", "slew_time", "slew", "time_for", "reach_deg", "kind", "angles_deg", "scenario_toml"):
        obj = cmgatlas.AgilityModel if name == "AgilityModel" else getattr(cmgatlas.AgilityModel, name)
        check(len((obj.__doc__ or "").strip()) > 20, f"{name} has no docstring")
    identity = [0.0, 0.0, 0.0, 1.0]
    raises_value_error(lambda: model.slew_time([0, 0, 0, 3], identity), "from = [0, 0, 0, 3]", "unit quaternion")
    raises_value_error(lambda: model.slew(identity, [0, 0, 0, float("nan")]), "to = [0, 0, 0, nan]")
    batch = np.tile(identity, (10, 1))
    batch[7] = [0.1, 0.0, 0.0, 0.0]
    raises_value_error(lambda: model.slew_time(np.tile(identity, (10, 1)), batch), "pair 7:", "to = [0.1, 0, 0, 0]")
    raises_value_error(lambda: model.slew_time(np.zeros((3, 3)), batch[:3]), "q_from", "(3, 3)")
    raises_value_error(lambda: model.slew_time(batch[:3], batch[:4]), "q_from has 3 rows and q_to 4")
    raises_value_error(lambda: model.time_for([1, 0, 0], angles[-1] + 1), "angle_deg")
    raises_value_error(lambda: model.time_for([0, 0, 0], 10), "axis")
    missing = tmp / "no_such_model.h5"
    raises_value_error(lambda: cmgatlas.AgilityModel(str(missing)), str(missing))
    reach = model.reach_deg([0, 0, 1], model.time_for([0, 0, 1], 75.0))
    check(abs(reach - 75.0) < 1e-6, f"reach_deg at the time of 75 deg about z: {reach}")


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    cli, tmp = sys.argv[1], pathlib.Path(sys.argv[2])
    tmp.mkdir(parents=True, exist_ok=True)
    h5, csv_path = build_model(cli, tmp)
    angles, dirs, T, scenario = check_file(h5, csv_path)
    model, twin = check_against_cli(cli, h5, csv_path)
    check_nodes(cli, h5, model, angles, dirs, T)
    check_properties_and_errors(model, twin, angles, scenario, tmp)
    if failures:
        print("\n".join(failures), file=sys.stderr)
        return 1
    print(f"cmgatlas {cmgatlas.__version__} module from {cmgatlas.__file__}: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
