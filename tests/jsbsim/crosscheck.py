"""JSBSim cross-check of x2c: the exported aircraft flown in JSBSim from x2c's trimmed state
with x2c's recorded control history, compared with x2c's own run. Two aircraft: the shipped
X-2C in the thesis's configuration (x2c_thesis: tables from Tornado, the thesis's thrust block,
which JSBSim takes exactly, for the shipped propeller and piston engine, which it cannot) and
aircraft/navion (slopes only, with Cm_alpha_dot, which JSBSim
takes from its aero/alphadot-rad_sec).

Usage: crosscheck.py X2C_BINARY WORK_DIR  (tests/jsbsim/run.sh makes the venv and calls it)

What is compared, and the bounds (stated once, here and in docs/jsbsim.md): V, h, theta, phi,
p, q, r agree within 1 % of the channel's range over the run, or within an absolute bound for
channels that hardly move (V 0.05 kt, h 0.2 ft, angles 0.05 deg, rates 0.1 deg/s).

On the ground (the X-2C with its gear, friction "anti-skid", JSBSim's brake law): the shipped
take-off from rest on the runway and the shipped landing from its approach, JSBSim on its own
FGLGear from x2c's first row with x2c's recorded controls (throttle, elevator, brake), at
DT_JSBSIM_GROUND. Bounds: V, h, theta, q and the distance run as above (1 % of the range);
lift-off time and distance within 3 %; touchdown time within 0.2 s, and the stopping distance
(touchdown to rest) within 5 %.

Past the stall (the embedded X-2C's [aero.stall], exported as blended +-180 deg tables): the
shipped stall manoeuvre, JSBSim from x2c's trimmed first row with x2c's recorded controls. Bounds:
V, h, theta, q, alpha and CL within 1 % of the channel's range up to x2c's CL_max; the time of
CL_max (the largest CL before the recovery) within 0.2 s; the break and what follows it (deep
stall, recovery, dive): V, h, theta, q and alpha within 1 % of each one's range over the whole
run.
The electric X-2C-like aircraft (x2c_electric: a brushless motor on an ideal supply turning the
APC 18x8E of JSBSim's wheel, JSBSim's brushless_dc_motor and FGPropeller) through throttle steps
from trim over 60 s: rpm, thrust, motor current, V and h within 1 % of each one's range.
`x2c propeller` reads the APC 18x8E propeller in JSBSim's wheel: its table and static thrust
against the same file read here, and its thrust falling with J (propeller_check).

A 1-cosine gust (x2c_thesis, the gust manoeuvre below): x2c's spatial gust along NED down,
JSBSim's cosine gust in its local frame with build-up, hold and decay times of the gust's
lengths over the trim airspeed, started at the same instant: V, h, theta, q within 1 % of each
one's range over 20 s. (x2c's gust is spatial: its distance is integrated at the true airspeed,
which the gust itself changes by under 0.5 %; JSBSim's is timed.)

Turbulence: JSBSim's Milspec Dryden (atmosphere/turb-type 3) at W20 = 30 kt (moderate, severity
4) at 500 ft, the aircraft held (forces/hold-down) in a 45 kt wind so that its airspeed and
height stay those of the x2c record (`x2c turbulence` at the same settings): sigma_u, sigma_v
and sigma_w each within 15 % over 4000 s. The differences in JSBSim's scaling (its altitude above sea level, first-order v and
w filters, forward Euler) are printed with the figures.

The SAS (x2c_sas, a copy of the X-2C with its [sas]): `x2c run --sas` through both doublets,
JSBSim with the exported SAS channel on (fcs/x2c/sas-on = 1, run every 20th 1/2400 s frame, so
that it samples at x2c's 120 Hz and holds between) and only the pilot's part of x2c's surfaces:
JSBSim closes the loop on its own state. V, h, theta, phi, p, q, r as above.

The same for a copy with 3 deg of stall hysteresis (x2c_hyst: JSBSim's <hysteresis_limits> and
2-D tables on aero/stall-hyst-norm), and its separation and reattachment times within two x2c
steps of JSBSim's.

Alignment: JSBSim integrates before it evaluates forces with new inputs, so a command set before
step k acts from step k+1; each command is set one JSBSim step early. JSBSim runs at
DT_JSBSIM with Adams-Bashforth 2 on every integrator, x2c with RK4 at its own 1/120 s.
"""
import csv
import math
import re
import subprocess
import sys
from pathlib import Path

import jsbsim

DT_JSBSIM = 1.0 / 2400.0
# On the ground JSBSim is flown at half that step: its touchdown bounce at 1/2400 s differs from
# its own at 1/4800 s by 0.5 deg/s in q, and at 1/9600 s by 4.7 deg/s (JSBSim's issue #1489: its
# friction solve may not converge); docs/jsbsim.md has the figures.
DT_JSBSIM_GROUND = 1.0 / 4800.0
M_PER_FT = 0.3048
MANEUVERS = ["elevator-doublet", "lateral-doublets"]
ROOT = Path(__file__).resolve().parents[2]
# (name, package argument: None for the embedded default; "x2c_cg" is made below)
AIRCRAFT = [("x2c_thesis", "x2c_thesis"), ("navion", str(ROOT / "aircraft" / "navion")), ("x2c_cg", "x2c_cg")]
# the c.g. moved 3 cm aft and 2 cm down from Tornado's reference point, body axes: x2c transfers
# the moments itself, JSBSim from its AERORP to its CG location
CG_OFFSET_M = [-0.03, 0.0, 0.02]
DURATION_S = 30.0
INTEGRATORS = ["rate/rotational", "rate/translational", "position/rotational", "position/translational"]
# The electric X-2C-like aircraft (x2c new --propulsion electric's motor and propeller, on an
# ideal supply: JSBSim's motor has no battery), the APC 18x8E from JSBSim's wheel; throttle steps
# from trim over 60 s; the ESC regenerates, as JSBSim's motor does
ELECTRIC = """[propulsion]
model = "electric"

[propulsion.propeller]
table = "tables/propeller.csv"
diameter_in = 18.0
blades = 2
inertia_kg_m2 = 0.001269
rotor_inertia_kg_m2 = 0.0002
position_m = [-0.324, 0.0, 0.0]
rotation = "counterclockwise"

[propulsion.motor]
kv_rpm_per_v = 380.0
resistance_ohm = 0.05
no_load_current_a = 1.0
regenerative = true
supply_v = 25.2
"""
THROTTLE_STEPS = """description = "throttle steps from trim"
start = "trim"
duration_s = 60.0

[[input]]
channel = "throttle"
shape = "step"
start_s = 5.0
amplitude = 0.2

[[input]]
channel = "throttle"
shape = "step"
start_s = 25.0
amplitude = -0.45

[[input]]
channel = "throttle"
shape = "step"
start_s = 45.0
amplitude = 0.25
"""
GUST_MANEUVER = """description = "a 1-cosine up-gust (6 ft/s over 60 ft, held 120 ft, dying away over 60 ft)"
start = "trim"
duration_s = 20.0

[[gust]]
axis = "down"
amplitude_fps = -6.0
length_ft = 60.0
hold_ft = 120.0
start_s = 2.0
"""
ABS_BOUND = {"V_kts": 0.05, "h_ft": 0.2, "theta_deg": 0.05, "phi_deg": 0.05, "p_dps": 0.1, "q_dps": 0.1, "r_dps": 0.1}


def limits(xml_text, name):
    m = re.search(r'<channel name="%s">.*?<range><min>([^<]+)</min><max>([^<]+)</max></range>' % name, xml_text, re.S)
    return float(m.group(1)), float(m.group(2))


THESIS_PROPULSION = "[propulsion]\nmax_thrust_lbf = 12.0\nlag_s = 0.5\n"


def package_copy(work, name, old, new):
    """A copy of the shipped X-2C named `name` in the thesis's configuration (its 12 lbf thrust
    with a 0.5 s lag for the shipped propeller and piston engine, and the take-off flown with it:
    fixtures/maneuvers/takeoff-thesis.toml), with the text `old` of its aircraft.toml replaced by
    `new` (once; it must be there)."""
    import shutil
    dst = work / name
    if dst.exists():
        shutil.rmtree(dst)
    shutil.copytree(ROOT / "aircraft" / "x2c", dst)
    shutil.copy(ROOT / "fixtures" / "maneuvers" / "takeoff-thesis.toml", dst / "maneuvers" / "takeoff.toml")
    toml = (dst / "aircraft.toml").read_text()
    a, b = toml.index("[propulsion]\n"), toml.index("[controls]\n")
    a = toml.rfind("\n\n", 0, a) + 2
    toml = toml[:a] + THESIS_PROPULSION + "\n" + toml[b:]
    assert old in toml, old
    toml = toml.replace('name = "x2c"', f'name = "{name}"', 1).replace(old, new, 1)
    (dst / "aircraft.toml").write_text(toml)
    return str(dst)


def thesis_package(work):
    return package_copy(work, "x2c_thesis", "[mass]\n", "[mass]\n")


# the c.g. moved 3 cm aft and 2 cm down (x2c_cg), JSBSim's brake law (x2c_ground), 3 deg of
# stall hysteresis (x2c_hyst)
def moved_cg_package(work):
    return package_copy(work, "x2c_cg", "[mass]\n", "[mass]\ncg_offset_m = [%r, %r, %r]\n" % tuple(CG_OFFSET_M))


def anti_skid_package(work):
    return package_copy(work, "x2c_ground", 'friction = "skid"', 'friction = "anti-skid"')


def hysteresis_package(work):
    return package_copy(work, "x2c_hyst", "[aero.stall]\n", "[aero.stall]\nhysteresis_deg = 3.0\n")


def norm(value_rad, lim):
    lo, hi = lim
    return value_rad / hi if value_rad >= 0 else -value_rad / lo


def main():
    exe, work = sys.argv[1], Path(sys.argv[2])
    work.mkdir(parents=True, exist_ok=True)
    failed = False
    only = [a for a in sys.argv[3:] if not a.startswith("--")]
    for name, package in AIRCRAFT:
        if only and name not in only:
            continue
        if package == "x2c_cg":
            package = moved_cg_package(work)
        elif package == "x2c_thesis":
            package = thesis_package(work)
        failed |= crosscheck(exe, work, name, [] if package is None else [package])
    if not only or "x2c_ground" in only:
        failed |= ground_crosscheck(exe, work, "x2c_ground", anti_skid_package(work))
    if not only or "propeller" in only:
        failed |= propeller_check(exe, work)
    if not only or "electric" in only:
        failed |= electric_crosscheck(exe, work)
    if not only or "gust" in only:
        failed |= gust_crosscheck(exe, work)
    if not only or "turbulence" in only:
        failed |= turbulence_check(exe, work)
    if not only or "sas" in only:
        failed |= sas_crosscheck(exe, work)
    if not only or "stall" in only:
        failed |= stall_crosscheck(exe, work, "x2c_thesis", [thesis_package(work)])
        failed |= stall_crosscheck(exe, work, "x2c_hyst", [hysteresis_package(work)])
    if failed:
        print("JSBSim and x2c disagree beyond the bounds")
        sys.exit(1)
    print("JSBSim and x2c agree within the bounds")


def crosscheck(exe, work, name, package):
    """Flies both manoeuvres of one aircraft; returns whether any channel failed."""
    root = work / f"jsbsim-{name}"
    subprocess.run([exe, "export", "jsbsim", *package, "--out", str(root), "--flat-earth", "--force"], check=True, stdout=subprocess.DEVNULL)
    xml = (root / "aircraft" / name / f"{name}.xml").read_text()
    lim = {n: limits(xml, n) for n in ["elevator", "aileron", "rudder"]}
    failed = False
    for man in MANEUVERS:
        out = work / f"{name}-{man}.csv"
        subprocess.run([exe, "run", *package, "--maneuver", man, "--duration", str(DURATION_S), "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(out.open())]
        got = []

        def record(fdm):
            got.append(flight_state(fdm))

        # x2c flies these with no ground near; keep the export's contacts clear of it
        dt_j = fly_jsbsim(root, name, rows, lim, rows[0]["alt_ft"] - 5000.0, record, rows[0]["throttle"], DT_JSBSIM)
        want_cols = {"V_kts": "tas_kts", "h_ft": "alt_ft", "theta_deg": "theta_deg", "phi_deg": "phi_deg", "p_dps": "p_dps", "q_dps": "q_dps", "r_dps": "r_dps"}
        print(f"{name} {man}: {len(rows)} samples, JSBSim dt {dt_j:.6f} s")
        if "--trace" in sys.argv:
            for k in range(0, len(rows), 120):
                print("   t", rows[k]["t_s"], " ".join(f"{c}:{got[k][c] - rows[k][w]:+.4f}" for c, w in [("V_kts", "tas_kts"), ("h_ft", "alt_ft"), ("theta_deg", "theta_deg"), ("q_dps", "q_dps")]))
        for ch, col in want_cols.items():
            failed |= channel(ch, [g[ch] for g in got], [r[col] for r in rows])
    return failed


def flight_state(fdm):
    """JSBSim's V, h, theta, phi, p, q, r in the units of x2c's record (kt, ft, deg, deg/s)."""
    return {
        "V_kts": fdm["velocities/vt-fps"] * M_PER_FT / (1852.0 / 3600.0),
        "h_ft": fdm["position/h-sl-ft"],
        "theta_deg": fdm["attitude/theta-deg"],
        "phi_deg": fdm["attitude/phi-deg"],
        "p_dps": math.degrees(fdm["velocities/p-rad_sec"]),
        "q_dps": math.degrees(fdm["velocities/q-rad_sec"]),
        "r_dps": math.degrees(fdm["velocities/r-rad_sec"]),
    }


def channel(ch, mine, ref, note=""):
    """One channel against x2c's: within 1 % of its range or its absolute bound; prints the
    line and returns whether it failed."""
    err = max(abs(a - b) for a, b in zip(mine, ref))
    rng = max(ref) - min(ref)
    bound = max(0.01 * rng, ABS_BOUND.get(ch, 0.0))
    ok = err <= bound
    print(f"  {ch:10s} range {rng:10.4f}  max |JSBSim - x2c| {err:10.6f}  bound {bound:8.4f}  {'ok' if ok else 'FAIL'}{note}")
    return not ok


def fly_jsbsim(root, name, rows, lim, terrain_ft, record, thrust_lag_start, dt_jsbsim, spin_up_s=0.0, after_first=None, before_step=None, properties=None):
    """Flies the exported aircraft in JSBSim from x2c's first row with x2c's recorded controls
    (surfaces, throttle and brakes), on ground at `terrain_ft`, the thrust lag starting from
    `thrust_lag_start` (the thrust as a fraction of the maximum); calls record(fdm) at each of
    x2c's instants. With `spin_up_s`, the airframe is first held at the first row (every
    integrator off) for that long while the propeller spins up at the first row's throttle:
    JSBSim cannot start a propeller at a given rpm. A JSBSim engine integrates its rpm in the
    step its throttle is set (before the airframe's next step), so its throttle is set on time,
    not one step early. `after_first(fdm)`, when given, is called after the first JSBSim step
    following each of x2c's instants but the last (what JSBSim computed there from that
    instant's state and controls). `properties` are set before `run_ic`."""
    dt_x = rows[1]["t_s"] - rows[0]["t_s"]
    sub = round(dt_x / dt_jsbsim)
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.set_dt(dt_x / sub)
    fdm.load_model(name)
    for p in INTEGRATORS:
        fdm[f"simulation/integrator/{p}"] = 2
    r0 = rows[0]
    fdm["ic/lat-geod-deg"] = 0.0
    fdm["ic/long-gc-deg"] = 0.0
    fdm["ic/terrain-elevation-ft"] = terrain_ft
    fdm["ic/h-sl-ft"] = r0["alt_ft"]
    fdm["ic/u-fps"] = r0["u_mps"] / M_PER_FT
    fdm["ic/v-fps"] = r0["v_mps"] / M_PER_FT
    fdm["ic/w-fps"] = r0["w_mps"] / M_PER_FT
    fdm["ic/phi-deg"] = r0["phi_deg"]
    fdm["ic/theta-deg"] = r0["theta_deg"]
    fdm["ic/psi-true-deg"] = r0["psi_deg"]
    fdm["ic/p-rad_sec"] = math.radians(r0["p_dps"])
    fdm["ic/q-rad_sec"] = math.radians(r0["q_dps"])
    fdm["ic/r-rad_sec"] = math.radians(r0["r_dps"])

    def command(row, throttle_row=None):
        fdm["fcs/throttle-cmd-norm"] = (throttle_row or row)["throttle"]
        fdm["fcs/elevator-cmd-norm"] = norm(math.radians(row["elevator_deg"]), lim["elevator"])
        fdm["fcs/aileron-cmd-norm"] = -norm(math.radians(row["aileron_deg"]), lim["aileron"])
        fdm["fcs/rudder-cmd-norm"] = -norm(math.radians(row["rudder_deg"]), lim["rudder"])
        for side in ["left", "right", "center"]:
            fdm[f"fcs/{side}-brake-cmd-norm"] = row["brake"]

    command(r0)
    for k, v in (properties or {}).items():
        fdm[k] = v
    fdm["fcs/x2c/throttle-initial"] = thrust_lag_start
    if spin_up_s > 0.0:
        for p in INTEGRATORS:
            fdm[f"simulation/integrator/{p}"] = 0
    fdm.run_ic()
    if spin_up_s > 0.0:
        for _ in range(round(spin_up_s / (dt_x / sub))):
            fdm.run()
        for p in INTEGRATORS:
            fdm[f"simulation/integrator/{p}"] = 2
    n = 0
    for k in range(len(rows)):
        if k > 0:
            for j in range(sub):
                early = rows[min((n + 1) // sub, len(rows) - 1)]
                command(early, rows[n // sub] if spin_up_s > 0.0 else None)
                if before_step is not None:
                    before_step(fdm, n * dt_x / sub)
                fdm.run()
                n += 1
                if j == 0 and after_first is not None:
                    after_first(fdm)
        record(fdm)
    return dt_x / sub


def ground_crosscheck(exe, work, name, package):
    """The take-off roll and the landing on the ground; returns whether a bound failed."""
    root = work / f"jsbsim-{name}"
    subprocess.run([exe, "export", "jsbsim", package, "--out", str(root), "--flat-earth", "--force"], check=True, stdout=subprocess.DEVNULL)
    xml = (root / "aircraft" / name / f"{name}.xml").read_text()
    lim = {n: limits(xml, n) for n in ["elevator", "aileron", "rudder"]}
    # thrust = throttle-pos x the maximum, no airspeed table (the X-2C's constant thrust)
    m = re.search(r'<force name="thrust" frame="BODY">\s*<function>\s*<product>\s*<property>fcs/x2c/throttle-pos</property>\s*<value>([^<]+)</value>\s*</product>', xml)
    max_thrust_n = float(m.group(1)) * 4.4482216152605
    failed = False
    for man, duration in [("takeoff", 15.0), ("landing", 25.0)]:
        out = work / f"{name}-{man}.csv"
        subprocess.run([exe, "run", package, "--maneuver", man, "--duration", str(duration), "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(out.open())]
        terrain_ft = rows[0]["alt_ft"] - rows[0]["agl_ft"]
        got = []

        def record(fdm):
            r = fdm["position/radius-to-vehicle-ft"] * M_PER_FT
            lat, lon = fdm["position/lat-geod-rad"], fdm["position/long-gc-rad"]
            got.append({"north_m": lat * r, "east_m": lon * r * math.cos(lat), "wow": fdm["gear/wow"],
                        "vg_mps": fdm["velocities/vg-fps"] * M_PER_FT, "agl_ft": fdm["position/h-agl-ft"],
                        "V_kts": fdm["velocities/vt-fps"] * M_PER_FT / (1852.0 / 3600.0),
                        "h_ft": fdm["position/h-sl-ft"], "theta_deg": fdm["attitude/theta-deg"],
                        "q_dps": math.degrees(fdm["velocities/q-rad_sec"])})

        # the take-off starts with the engine at rest and the throttle open: the lag starts at
        # x2c's thrust, not at its throttle
        dt_j = fly_jsbsim(root, name, rows, lim, terrain_ft, record, rows[0]["thrust_n"] / max_thrust_n, DT_JSBSIM_GROUND)
        t = [r["t_s"] for r in rows]
        x2c_pos = [(r["north_m"], r["east_m"]) for r in rows]
        j_pos = [(g["north_m"] - got[0]["north_m"], g["east_m"] - got[0]["east_m"]) for g in got]
        x0 = x2c_pos[0]
        x2c_pos = [(a - x0[0], b - x0[1]) for a, b in x2c_pos]
        dist = lambda p, q: math.hypot(p[0] - q[0], p[1] - q[1])
        print(f"{name} {man}: {len(rows)} samples, JSBSim dt {dt_j:.6f} s, terrain {terrain_ft:.2f} ft")
        if "--trace" in sys.argv:
            for k in range(0, len(rows), 6 if "--fine" in sys.argv else 60):
                print(f"   t {t[k]:6.2f} th {rows[k]['theta_deg']:7.3f} {got[k]['theta_deg']:7.3f} q {rows[k]['q_dps']:7.2f} {got[k]['q_dps']:7.2f} x2c on {rows[k]['on_ground']:.0f} agl {rows[k]['agl_ft']:8.3f} d {dist(x2c_pos[k], (0, 0)):8.3f}  JSBSim wow {got[k]['wow']:.0f} agl {got[k]['agl_ft']:8.3f} d {dist(j_pos[k], (0, 0)):8.3f}")

        # the whole run, channel by channel, as in the air: 1 % of the range
        j_dist = [dist(p, (0, 0)) for p in j_pos]
        x_dist = [dist(p, (0, 0)) for p in x2c_pos]
        for ch, col in [("V_kts", "tas_kts"), ("h_ft", "alt_ft"), ("theta_deg", "theta_deg"), ("q_dps", "q_dps"), ("dist_m", None)]:
            ref = x_dist if col is None else [r[col] for r in rows]
            mine = j_dist if col is None else [g[ch] for g in got]
            failed |= channel(ch, mine, ref)

        def check(what, x2c_value, jsb_value, bound, unit):
            err = abs(jsb_value - x2c_value)
            ok = err <= bound
            print(f"  {what:22s} x2c {x2c_value:10.4f}  JSBSim {jsb_value:10.4f} {unit:2s} |diff| {err:8.4f}  bound {bound:8.4f}  {'ok' if ok else 'FAIL'}")
            return not ok

        if man == "takeoff":
            k_x = next(k for k, r in enumerate(rows) if r["event_code"] == 2)
            k_j = next(k for k in range(1, len(got)) if got[k - 1]["wow"] and not got[k]["wow"])
            failed |= check("lift-off time", t[k_x], t[k_j], 0.03 * t[k_x], "s")
            failed |= check("lift-off distance", dist(x2c_pos[k_x], (0, 0)), dist(j_pos[k_j], (0, 0)), 0.03 * dist(x2c_pos[k_x], (0, 0)), "m")
        else:
            k_x = next(k for k, r in enumerate(rows) if r["event_code"] == 1)
            k_j = next(k for k in range(1, len(got)) if got[k]["wow"] and not got[k - 1]["wow"])
            s_x = next(k for k, r in enumerate(rows) if r["event_code"] == 8)
            s_j = next(k for k in range(k_j, len(got)) if got[k]["vg_mps"] < 0.01)
            failed |= check("touchdown time", t[k_x], t[k_j], 0.2, "s")
            roll_x = dist(x2c_pos[s_x], x2c_pos[k_x])
            roll_j = dist(j_pos[s_j], j_pos[k_j])
            failed |= check("stopping distance", roll_x, roll_j, 0.05 * roll_x, "m")
    return failed


def stall_crosscheck(exe, work, name, package):
    """The shipped stall manoeuvre (of the embedded X-2C, or of `package`); returns whether a
    bound failed."""
    root = work / f"jsbsim-{name}-stall"
    subprocess.run([exe, "export", "jsbsim", *package, "--out", str(root), "--flat-earth", "--force"], check=True, stdout=subprocess.DEVNULL)
    xml = (root / "aircraft" / name / f"{name}.xml").read_text()
    lim = {n: limits(xml, n) for n in ["elevator", "aileron", "rudder"]}
    out = work / f"{name}-stall.csv"
    subprocess.run([exe, "run", *package, "--maneuver", "stall", "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(out.open())]
    got = []

    def record(fdm):
        got.append({"V_kts": fdm["velocities/vt-fps"] * M_PER_FT / (1852.0 / 3600.0), "h_ft": fdm["position/h-sl-ft"],
                    "theta_deg": fdm["attitude/theta-deg"], "q_dps": math.degrees(fdm["velocities/q-rad_sec"]),
                    "alpha_deg": math.degrees(fdm["aero/alpha-rad"]), "CL": fdm["aero/x2c/CL"],
                    "hyst": fdm["aero/stall-hyst-norm"]})

    dt_j = fly_jsbsim(root, name, rows, lim, rows[0]["alt_ft"] - 5000.0, record, rows[0]["throttle"], DT_JSBSIM)
    t = [r["t_s"] for r in rows]
    # the recovery starts at the first elevator input after the pull (22.5 s in the shipped file)
    recovery = 22.5
    before = [k for k in range(len(rows)) if t[k] < recovery]
    k_x = max(before, key=lambda k: rows[k]["CL"])
    k_j = max(before, key=lambda k: got[k]["CL"])
    print(f"{name} stall: {len(rows)} samples, JSBSim dt {dt_j:.6f} s; x2c CL_max {rows[k_x]['CL']:.4f} at {t[k_x]:.3f} s, alpha {rows[k_x]['alpha_deg']:.3f} deg")
    if "--trace" in sys.argv:
        for k in range(0, len(rows), 60):
            print(f"   t {t[k]:6.2f} alpha {rows[k]['alpha_deg']:7.3f} {got[k]['alpha_deg']:7.3f} CL {rows[k]['CL']:7.4f} {got[k]['CL']:7.4f} q {rows[k]['q_dps']:7.2f} {got[k]['q_dps']:7.2f}")
    failed = False
    for ch, col in [("V_kts", "tas_kts"), ("h_ft", "alt_ft"), ("theta_deg", "theta_deg"), ("q_dps", "q_dps"), ("alpha_deg", "alpha_deg"), ("CL", "CL")]:
        whole = max(abs(g[ch] - r[col]) for g, r in zip(got, rows))
        failed |= channel(ch, [g[ch] for g in got[: k_x + 1]], [r[col] for r in rows[: k_x + 1]], f"  (whole run {whole:.4f})")
    err = abs(t[k_j] - t[k_x])
    ok = err <= 0.2
    failed |= not ok
    print(f"  {'CL_max time':22s} x2c {t[k_x]:10.4f}  JSBSim {t[k_j]:10.4f} s  |diff| {err:8.4f}  bound   0.2000  {'ok' if ok else 'FAIL'}")
    # the break and what follows (deep stall, recovery, the dive): the whole run, 1 % of range
    for ch, col in [("V_kts", "tas_kts"), ("h_ft", "alt_ft"), ("theta_deg", "theta_deg"), ("q_dps", "q_dps"), ("alpha_deg", "alpha_deg")]:
        failed |= channel(ch + "*", [g[ch] for g in got], [r[col] for r in rows], "  (* the whole run)")
    m = re.search(r"<hysteresis_limits unit=\"RAD\"> <min>([^<]+)</min> <max>([^<]+)</max>", xml)
    if m:
        # x2c's hysteresis state from its alpha after each step (as its engine sets it), against
        # JSBSim's aero/stall-hyst-norm: the separation and the reattachment within two x2c
        # steps (x2c switches at the end of its 1/120 s step, JSBSim at its own 1/2400 s)
        lo, hi = float(m.group(1)), float(m.group(2))
        flag, x_flags = False, []
        for r in rows:
            a = math.radians(r["alpha_deg"])
            flag = True if a > hi else (False if a < lo else flag)
            x_flags.append(flag)
        def switches(flags):
            return [(t[k], flags[k]) for k in range(1, len(flags)) if flags[k] != flags[k - 1]]
        sx, sj = switches(x_flags), switches([g["hyst"] > 0.5 for g in got])
        ok = len(sx) == len(sj) == 2 and all(a[1] == b[1] and abs(a[0] - b[0]) <= 2.0 / 120.0 for a, b in zip(sx, sj))
        failed |= not ok
        print(f"  {'hysteresis switches':22s} x2c {[round(a, 4) for a, _ in sx]}  JSBSim {[round(a, 4) for a, _ in sj]} s  bound 2 steps (0.0167 s)  {'ok' if ok else 'FAIL'}")
    return failed


def electric_crosscheck(exe, work):
    """The electric aircraft's throttle steps in both; returns whether a bound failed."""
    name = "x2c_electric"
    pkg = package_copy(work, name, THESIS_PROPULSION, ELECTRIC)
    venv_engine = Path(jsbsim.get_default_root_dir()) / "engine" / "APC_18x8E.xml"
    subprocess.run([exe, "propeller", "--jsbsim", str(venv_engine), "--out", str(Path(pkg) / "tables" / "propeller.csv"), "--force"], check=True, stdout=subprocess.DEVNULL)
    man = work / "throttle-steps.toml"
    man.write_text(THROTTLE_STEPS)
    root = work / f"jsbsim-{name}"
    subprocess.run([exe, "export", "jsbsim", pkg, "--out", str(root), "--flat-earth", "--force"], check=True, stdout=subprocess.DEVNULL)
    xml = (root / "aircraft" / name / f"{name}.xml").read_text()
    lim = {n: limits(xml, n) for n in ["elevator", "aileron", "rudder"]}
    out = work / f"{name}.csv"
    subprocess.run([exe, "run", pkg, "--maneuver", str(man), "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(out.open())]
    got = []

    def record(fdm):
        got.append({
            "rpm": fdm["propulsion/engine[0]/propeller-rpm"],
            "thrust_n": fdm["propulsion/engine[0]/thrust-lbs"] * 4.4482216152605,
            "V_kts": fdm["velocities/vt-fps"] * M_PER_FT / (1852.0 / 3600.0),
            "h_ft": fdm["position/h-sl-ft"],
        })

    currents = []
    dt_j = fly_jsbsim(root, name, rows, lim, rows[0]["alt_ft"] - 5000.0, record, rows[0]["throttle"], DT_JSBSIM, spin_up_s=3.0,
                      after_first=lambda fdm: currents.append(fdm["propulsion/engine[0]/current-amperes"]))
    print(f"{name} throttle steps: {len(rows)} samples, JSBSim dt {dt_j:.6f} s (propeller spun up for 3 s, airframe held)")
    failed = False
    for ch, col in [("rpm", "rpm"), ("thrust_n", "thrust_n"), ("V_kts", "tas_kts"), ("h_ft", "alt_ft")]:
        failed |= channel(ch, [g[ch] for g in got], [r[col] for r in rows])
    # x2c's row k shows the current at row k's state and throttle; JSBSim computes it in its
    # first step after that instant (its motor runs before it integrates the shaft)
    failed |= channel("current_a", currents, [r["motor_current_a"] for r in rows[:-1]], " (JSBSim's first step after each row)")
    return failed


def gust_crosscheck(exe, work):
    """x2c's 1-cosine gust against JSBSim's cosine gust; returns whether a bound failed.

    Two parts. The profile: `x2c turbulence --gust` (flown straight at a constant airspeed, so
    that x2c's spatial gust is the timed one JSBSim has) against JSBSim's cosine gust with
    build-up, hold and decay times of the lengths over that airspeed, read at the middle of each
    x2c step (x2c holds a gust at its value there). The response: the thesis aircraft through the
    gust manoeuvre in x2c, and in JSBSim with x2c's recorded total wind (held over each x2c
    step, as x2c holds it): in flight the two differ by design, x2c's gust being spatial (its
    distance integrated at the airspeed, which the gust changes by a few per cent), JSBSim's
    timed."""
    failed = False
    # the profile
    v_kts = 45.0
    v_fps = v_kts * (1852.0 / 3600.0) / M_PER_FT
    dt = 1.0 / 120.0
    prof = work / "gust-profile.csv"
    subprocess.run([exe, "turbulence", "--gust", "axis=down,amplitude_fps=-6,length_ft=60,hold_ft=120,start_s=2", "--tas-kts", str(v_kts), "--duration", "8", "--out", str(prof), "--force"], check=True, stdout=subprocess.DEVNULL)
    mine = [float(r["wind_down_mps"]) for r in csv.DictReader(prof.open())]
    name = "x2c_thesis"
    pkg = thesis_package(work)
    root = work / f"jsbsim-{name}"
    subprocess.run([exe, "export", "jsbsim", pkg, "--out", str(root), "--flat-earth", "--force"], check=True, stdout=subprocess.DEVNULL)
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.set_dt(dt / 2.0)
    fdm.load_model(name)
    fdm["ic/h-sl-ft"] = 5000.0
    fdm["ic/u-fps"] = v_fps
    fdm.run_ic()
    fdm["forces/hold-down"] = 1
    ref = []

    def start_gust():
        fdm["atmosphere/cosine-gust/startup-duration-sec"] = 60.0 / v_fps
        fdm["atmosphere/cosine-gust/steady-duration-sec"] = 120.0 / v_fps
        fdm["atmosphere/cosine-gust/end-duration-sec"] = 60.0 / v_fps
        fdm["atmosphere/cosine-gust/magnitude-ft_sec"] = 6.0
        fdm["atmosphere/cosine-gust/frame"] = 3
        fdm["atmosphere/cosine-gust/X-velocity-ft_sec"] = 0.0
        fdm["atmosphere/cosine-gust/Y-velocity-ft_sec"] = 0.0
        fdm["atmosphere/cosine-gust/Z-velocity-ft_sec"] = -1.0
        fdm["atmosphere/cosine-gust/start"] = 1

    # JSBSim's gust clock counts from the step after the one that sees `start` (its first
    # update adds its step before it evaluates): started one JSBSim step (dt/2) before 2 s, its
    # value after the step that ends at t + dt/2 is the gust at t + dt/2 - 2 s
    for k in range(len(mine)):
        fdm.run()
        ref.append(fdm["atmosphere/total-wind-down-fps"] * M_PER_FT)
        if abs((k + 1) * dt - 2.0) < 1e-9:
            start_gust()
        fdm.run()
    print(f"1-cosine gust profile at {v_kts} kt: {len(mine)} samples (JSBSim read at each x2c step's middle)")
    failed |= channel("wind_down_mps", ref, mine)
    # the response
    man = work / "gust.toml"
    man.write_text(GUST_MANEUVER)
    xml = (root / "aircraft" / name / f"{name}.xml").read_text()
    lim = {n: limits(xml, n) for n in ["elevator", "aileron", "rudder"]}
    out = work / f"{name}-gust.csv"
    subprocess.run([exe, "run", pkg, "--maneuver", str(man), "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(out.open())]
    dt_x = rows[1]["t_s"] - rows[0]["t_s"]

    def before_step(fdm, t):
        k = min(int(t / dt_x + 1e-9), len(rows) - 1)
        fdm["atmosphere/wind-north-fps"] = rows[k]["wind_north_mps"] / M_PER_FT
        fdm["atmosphere/wind-east-fps"] = rows[k]["wind_east_mps"] / M_PER_FT
        fdm["atmosphere/wind-down-fps"] = rows[k]["wind_down_mps"] / M_PER_FT

    got = []

    def record(fdm):
        got.append(flight_state(fdm))

    dt_j = fly_jsbsim(root, name, rows, lim, rows[0]["alt_ft"] - 5000.0, record, rows[0]["throttle"], DT_JSBSIM, before_step=before_step)
    print(f"{name} through the 1-cosine gust: {len(rows)} samples, JSBSim dt {dt_j:.6f} s, x2c's total wind")
    for ch, col in [("V_kts", "tas_kts"), ("h_ft", "alt_ft"), ("theta_deg", "theta_deg"), ("q_dps", "q_dps")]:
        failed |= channel(ch, [g[ch] for g in got], [r[col] for r in rows])
    return failed


def sas_gains(xml):
    """The exported SAS's gains (rad per rad or rad/s), read from its channel."""
    def gain(name, prop):
        m = re.search(r'<fcs_function name="fcs/x2c/sas-%s-rad">.*?<value>([^<]+)</value><property>%s</property>' % (name, re.escape(prop)), xml, re.S)
        return float(m.group(1))
    return {
        "k_q": gain("elevator", "velocities/q-rad_sec"),
        "k_phi": gain("aileron", "attitude/phi-rad"),
        "k_p": gain("aileron", "velocities/p-rad_sec"),
        "k_r": gain("rudder", "velocities/r-rad_sec"),
    }


def sas_crosscheck(exe, work):
    """`x2c run --sas` against the exported SAS flown by JSBSim's own flight control system;
    returns whether a channel failed.

    The export's SAS channel (fcs/x2c/sas-on = 1) runs every 20th JSBSim frame at 2400 Hz
    (`--fdm-rate-hz 2400`): it samples JSBSim's state at the start of each x2c step and holds
    its output over it, as x2c's controller does. The closed loop is JSBSim's: it is fed only
    the pilot's part of x2c's surfaces, x2c's recorded surface less its SAS term from x2c's
    recorded rates and bank at that instant, and adds its own SAS term from its own state. The
    pilot's deflections stay inside the limits, so JSBSim clipping the pilot's part before the
    sum changes nothing; no rate limit binds."""
    name = "x2c_sas"
    pkg = package_copy(work, name, "[mass]\n", "[mass]\n")
    root = work / f"jsbsim-{name}"
    subprocess.run([exe, "export", "jsbsim", pkg, "--out", str(root), "--flat-earth", "--fdm-rate-hz", str(round(1.0 / DT_JSBSIM)), "--force"], check=True, stdout=subprocess.DEVNULL)
    xml = (root / "aircraft" / name / f"{name}.xml").read_text()
    assert '<channel name="sas" execrate="20">' in xml
    lim = {n: limits(xml, n) for n in ["elevator", "aileron", "rudder"]}
    k = sas_gains(xml)
    failed = False
    for man in MANEUVERS:
        out = work / f"{name}-{man}-sas.csv"
        subprocess.run([exe, "run", pkg, "--sas", "--maneuver", man, "--duration", str(DURATION_S), "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
        rows = [{c: float(v) for c, v in r.items()} for r in csv.DictReader(out.open())]
        pilot = []
        sas_range = {"elevator": [], "aileron": [], "rudder": []}
        for r in rows:
            p, q, rr, phi = (math.radians(r[c]) for c in ["p_dps", "q_dps", "r_dps", "phi_deg"])
            term = {"elevator": k["k_q"] * q, "aileron": k["k_phi"] * phi + k["k_p"] * p, "rudder": k["k_r"] * rr}
            pr = dict(r)
            for n, t in term.items():
                pr[f"{n}_deg"] = r[f"{n}_deg"] - math.degrees(t)
                sas_range[n].append(math.degrees(t))
                lo, hi = lim[n]
                assert math.radians(pr[f"{n}_deg"]) >= lo and math.radians(pr[f"{n}_deg"]) <= hi, (man, n, pr[f"{n}_deg"])
            pilot.append(pr)
        got = []

        def record(fdm):
            got.append(flight_state(fdm))

        dt_j = fly_jsbsim(root, name, pilot, lim, rows[0]["alt_ft"] - 5000.0, record, rows[0]["throttle"], DT_JSBSIM, properties={"fcs/x2c/sas-on": 1.0})
        spans = ", ".join(f"{n} {max(v) - min(v):.3f}" for n, v in sas_range.items())
        print(f"{name} {man} with the SAS: {len(rows)} samples, JSBSim dt {dt_j:.6f} s, the SAS terms' ranges (deg): {spans}")
        for ch, col in [("V_kts", "tas_kts"), ("h_ft", "alt_ft"), ("theta_deg", "theta_deg"), ("phi_deg", "phi_deg"), ("p_dps", "p_dps"), ("q_dps", "q_dps"), ("r_dps", "r_dps")]:
            failed |= channel(ch, [g[ch] for g in got], [r[col] for r in rows])
    return failed


def turbulence_check(exe, work):
    """sigma_w of JSBSim's Milspec Dryden against x2c's at the same settings."""
    duration, dt = 4000.0, 1.0 / 120.0
    h_ft, v_kts, w20_kts = 500.0, 45.0, 30.0
    out = work / "turbulence.csv"
    subprocess.run([exe, "turbulence", "--severity", "moderate", "--alt-ft", str(h_ft), "--tas-kts", str(v_kts), "--duration", str(duration), "--seed", "5", "--out", str(out), "--force"], check=True, stdout=subprocess.DEVNULL)
    x = [[float(r["gust_u_mps"]), float(r["gust_v_mps"]), float(r["gust_w_mps"])] for r in csv.DictReader(out.open())]
    name = "x2c_thesis"
    root = work / f"jsbsim-{name}"
    if not root.exists():
        subprocess.run([exe, "export", "jsbsim", thesis_package(work), "--out", str(root), "--flat-earth", "--force"], check=True, stdout=subprocess.DEVNULL)
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.set_dt(dt)
    fdm.load_model(name)
    fdm["simulation/randomseed"] = 5
    v_fps = v_kts * (1852.0 / 3600.0) / M_PER_FT
    fdm["ic/terrain-elevation-ft"] = 0.0
    fdm["ic/h-sl-ft"] = h_ft
    fdm["ic/u-fps"] = 0.0
    fdm["ic/psi-true-deg"] = 0.0
    fdm.run_ic()
    # a wind from the north at the airspeed: held in place, the aircraft sees 45 kt (the wind is
    # set after run_ic, which would reset it)
    fdm["forces/hold-down"] = 1
    fdm["atmosphere/wind-north-fps"] = -v_fps
    fdm["atmosphere/turb-type"] = 3
    fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = w20_kts * (1852.0 / 3600.0) / M_PER_FT
    fdm["atmosphere/turbulence/milspec/severity"] = 4
    j = []
    for _ in range(round(duration / dt)):
        fdm.run()
        j.append([fdm["atmosphere/turb-north-fps"] * M_PER_FT, fdm["atmosphere/turb-east-fps"] * M_PER_FT, fdm["atmosphere/turb-down-fps"] * M_PER_FT])
    vt_kts = fdm["velocities/vt-fps"] * M_PER_FT / (1852.0 / 3600.0)
    h_end = fdm["position/h-sl-ft"]

    def sd(col):
        m = sum(col) / len(col)
        return math.sqrt(sum((c - m) ** 2 for c in col) / len(col))

    sx = [sd([r[i] for r in x]) for i in range(3)]
    sj = [sd([r[i] for r in j]) for i in range(3)]
    print(f"turbulence Milspec, W20 {w20_kts} kt, {h_ft} ft, {v_kts} kt ({duration} s; JSBSim held at {vt_kts:.2f} kt, {h_end:.1f} ft):")
    print(f"  sigma u v w  x2c {sx[0]:.3f} {sx[1]:.3f} {sx[2]:.3f} m/s   JSBSim (north, east, down) {sj[0]:.3f} {sj[1]:.3f} {sj[2]:.3f} m/s")
    print("  JSBSim differs in: its low-altitude formulas take the height above sea level; its v and w are first-order filters with half the time constant (the same variance and zero-frequency level, a high-frequency tail 4/3 as large); forward Euler; u and v rotated by the wind's heading")
    # sigma_w by both is 0.1 W20, the normalization; sigma_u and sigma_v also take the
    # low-altitude ratio and, in JSBSim, the rotation by the wind's heading
    failed = False
    for k, name in enumerate(["sigma_u", "sigma_v", "sigma_w"]):
        err = abs(sj[k] / sx[k] - 1.0)
        ok = err <= 0.15
        failed |= not ok
        print(f"  {name:12s} x2c {sx[k]:10.4f}  JSBSim {sj[k]:10.4f} m/s |diff| {100 * err:6.2f} %  bound 15 %  {'ok' if ok else 'FAIL'}")
    return failed


def propeller_check(exe, work):
    """The APC 18x8E propeller shipped in JSBSim's wheel, read by `x2c propeller`, against the
    same file read here with Python's own XML parser: the table as written (within its 4
    printed decimals) and the static thrust T = C_T(0) rho n^2 D^4 at 10 000 rpm, sea level
    (1e-9); and its thrust falls with speed: C_T at J = 0.4 is below 45 % of the static C_T."""
    import xml.etree.ElementTree as ET
    path = Path(jsbsim.__file__).parent / "engine" / "APC_18x8E.xml"
    root = ET.parse(path).getroot()
    rows = lambda name: [tuple(map(float, l.split())) for l in root.find(f"table[@name='{name}']/tableData").text.strip().splitlines()]
    ct, cp = rows("C_THRUST"), rows("C_POWER")
    d = float(root.find("diameter").text) * 0.0254
    out = work / "apc18x8e.csv"
    res = subprocess.run([exe, "propeller", "--jsbsim", str(path), "--rpm", "10000", "--out", str(out), "--force"], check=True, capture_output=True, text=True)
    mine = [tuple(map(float, l.split(","))) for l in out.read_text().splitlines()[1:]]
    table_ok = len(mine) == len(ct) and all(abs(a[0] - b[0]) < 1e-12 and abs(a[1] - b[1]) < 1e-12 and abs(a[2] - c[1]) < 1e-12 for a, b, c in zip(mine, ct, cp))
    n, rho = 10000.0 / 60.0, 1.225
    # the CT_RPM_FACTOR is 1.000 at 10 000 rpm (the data's own speed)
    t_hand = ct[0][1] * rho * n * n * d ** 4
    t_x2c = float(re.search(r"thrust ([0-9.]+) N", res.stdout).group(1))
    ok = table_ok and abs(t_x2c - t_hand) <= 0.0005 + 1e-9 * t_hand
    print(f"propeller APC 18x8E: {len(mine)} rows; static thrust at 10000 rpm x2c {t_x2c:.3f} N, by hand {t_hand:.3f} N  {'ok' if ok else 'FAIL'}")
    def ct_at(j):
        for (j0, c0), (j1, c1) in zip(ct, ct[1:]):
            if j0 <= j <= j1:
                return c0 + (c1 - c0) * (j - j0) / (j1 - j0)
    ratio = ct_at(0.4) / ct[0][1]
    falls = ratio < 0.45
    print(f"  C_T(J = 0.4) / C_T(0) = {ratio:.4f} (below 0.45)  {'ok' if falls else 'FAIL'}")
    return not (ok and falls)


if __name__ == "__main__":
    main()
