"""pymavlink as PX4 against `x2c sitl px4`: it connects to the simulator's TCP port, decodes
HIL_SENSOR and HIL_GPS and checks their units and signs against the truth given on the command
line, then answers each HIL_SENSOR with HIL_ACTUATOR_CONTROLS (lockstep, PX4's plane outputs:
[5] left aileron -0.5 and [6] right aileron +0.5, a roll to the right) and sees the roll rate
answer. Usage: px4_client.py HOST:PORT LAT_DEG LON_DEG ALT_M. Prints "px4 ok" and exits 0.
"""
import math
import os
import sys

os.environ["MAVLINK20"] = "1"
from pymavlink import mavutil  # noqa: E402


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        sys.exit(1)


def main():
    addr, lat, lon, alt = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    m = mavutil.mavlink_connection(f"tcp:{addr}", source_system=1, source_component=1)
    s = m.recv_match(type="HIL_SENSOR", blocking=True, timeout=10)
    check(s is not None, "HIL_SENSOR received")
    check(s.fields_updated & 0x1FFF == 0x1FFF, f"fields_updated {s.fields_updated:#x} has every group")
    check(abs(s.zacc + 9.80665) < 0.2 and abs(s.xacc) < 1.0, f"specific force z {s.zacc:.3f} m/s^2 (level: about -g)")
    # US 1976 at the altitude: p = 1013.25 (1 - 2.25577e-5 h)^5.25588 hPa
    p = 1013.25 * (1 - 2.25577e-5 * alt) ** 5.25588
    check(abs(s.abs_pressure - p) < 0.5, f"abs_pressure {s.abs_pressure:.2f} hPa (US 1976: {p:.2f})")
    check(abs(s.pressure_alt - alt) < 2.0, f"pressure_alt {s.pressure_alt:.1f} m")
    check(abs(s.temperature - (15.0 - 0.0065 * alt)) < 0.1, f"temperature {s.temperature:.2f} degC")
    check(s.diff_pressure > 2.0, f"diff_pressure {s.diff_pressure:.3f} hPa")
    g = m.recv_match(type="HIL_GPS", blocking=True, timeout=10)
    check(g is not None and g.fix_type == 3, "HIL_GPS with a 3-D fix")
    check(abs(g.lat * 1e-7 - lat) < 1e-4 and abs(g.lon * 1e-7 - lon) < 1e-4, f"lat lon {g.lat * 1e-7:.6f} {g.lon * 1e-7:.6f}")
    check(abs(g.alt * 1e-3 - alt) < 1.0, f"alt {g.alt * 1e-3:.2f} m (mm on the wire)")
    check(1500 < g.vel < 3500, f"ground speed {g.vel} cm/s")
    controls = [0.0] * 16
    controls[4], controls[5], controls[6] = 0.6, -0.5, 0.5
    p_end = 0.0
    for _ in range(250):
        s = m.recv_match(type="HIL_SENSOR", blocking=True, timeout=5)
        if s is None:
            break
        m.mav.hil_actuator_controls_send(s.time_usec, controls, 1 | 128, 1)
        p_end = s.xgyro
    check(p_end > 0.05, f"roll rate {p_end:.3f} rad/s after 1 s of right aileron")
    print("px4 ok")


main()
