//! `x2c new NAME --tornado DIR --mass-kg M` (issue 26, item 1): the airframe derived from the
//! set's geometry and the mass, held to hand calculations of its rules, on two designs (the
//! glider of ../shared/tornado/glider-v7, copied to fixtures, and the X-2C), and its bad input.

use crate::common;
use std::path::{Path, PathBuf};
use x2c::sim::models::aircraft::{Aircraft, Propulsion};
use x2c::sim::models::gear::ContactKind;

/// `x2c new NAME --tornado SET` with `args`, in `dir`: the exit code and what it printed.
fn new(dir: &Path, name: &str, set: &str, args: &[&str]) -> (Option<i32>, String) {
    let o = common::x2c()
        .current_dir(dir)
        .args(["new", name, "--tornado"])
        .arg(common::repo(&format!("fixtures/tornado/{set}")))
        .args(args)
        .output()
        .unwrap();
    (o.status.code(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

fn made(dir: &Path, name: &str, set: &str, args: &[&str]) -> PathBuf {
    let (code, out) = new(dir, name, set, args);
    assert_eq!(code, Some(0), "{out}");
    dir.join("aircraft").join(name)
}

fn aircraft(pkg: &Path) -> Aircraft {
    x2c::package::Package::load(pkg).unwrap().aircraft().unwrap()
}

/// The two designs, with only the mass given (the X-2C with its pusher layout).
fn designs(dir: &Path) -> Vec<(PathBuf, f64)> {
    vec![
        (made(dir, "glider", "glider-v7", &["--mass-kg", "2.5"]), 2.5),
        (made(dir, "xawk", "x2c-v7", &["--weight-lbf", "40", "--propeller", "pusher"]), 40.0 * 0.453_592_37),
    ]
}

#[test]
fn a_design_from_each_tornado_set_passes_check_and_marks_what_was_derived() {
    let tmp = tempfile::tempdir().unwrap();
    for (pkg, _) in designs(tmp.path()) {
        let o = common::x2c().arg("check").arg(&pkg).output().unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{}:\n{out}", pkg.display());
        let text = std::fs::read_to_string(pkg.join("aircraft.toml")).unwrap();
        // every airframe section carries its rule
        for key in ["length_m", "diameter_m", "kv_rpm_per_v", "cells", "cd0", "tas0_mps", "aoa0_deg", "cl_max"] {
            let line = text.lines().find(|l| l.starts_with(&format!("{key} ="))).unwrap_or_else(|| panic!("{key}"));
            assert!(line.contains("# derived:"), "{key}: {line}");
        }
        assert!(
            text.contains("[[aero.table]]") && pkg.join("surfaces.toml").exists() && pkg.join("propeller.csv").exists()
        );
        let geometry = std::fs::read_to_string(pkg.join("geometry.toml")).unwrap();
        assert!(geometry.contains("# refine") && geometry.contains("nose_position_m"), "{geometry}");
        for m in ["takeoff", "landing", "stall", "circuit", "pitch-doublet", "roll-doublet", "uncommanded", "gust"] {
            assert!(pkg.join(format!("maneuvers/{m}.toml")).exists(), "{m}");
        }
    }
}

/// The wheels: (x, y, the static contact height under the c.g., the static load) each, from
/// the package as loaded (the spring's sag under its load taken off the extended strut).
fn wheels(ac: &Aircraft) -> Vec<(String, f64, f64, f64, f64)> {
    ac.ground
        .contacts
        .iter()
        .filter(|c| matches!(c.kind, ContactKind::Wheel { .. }))
        .map(|c| (c.name.clone(), c.position_m.x, c.position_m.y, c.position_m.z, c.spring_n_per_m))
        .collect()
}

#[test]
fn the_laid_out_gear_gives_the_tip_back_angle_nose_load_and_turnover_of_its_rules() {
    let tmp = tempfile::tempdir().unwrap();
    for (pkg, mass) in designs(tmp.path()) {
        let ac = aircraft(&pkg);
        let w = mass * 9.806_65;
        let ws = wheels(&ac);
        assert_eq!(ws.len(), 3, "{ws:?}");
        let (nose, main) = (&ws[0], &ws[1]);
        assert_eq!(nose.0, "nose");
        // the loads each spring carries at rest: moment balance about the c.g. by hand
        let (a_n, a_m) = (nose.1, -main.1);
        let nose_share = a_m / (a_m + a_n);
        assert!((nose_share - 0.10).abs() < 1e-3, "{}: nose share {nose_share}", pkg.display());
        // every spring sags alike (the same static deflection), so the springs carry the shares
        let sag_nose = nose_share * w / nose.4;
        let sag_main = 0.5 * (1.0 - nose_share) * w / main.4;
        assert!((sag_nose - sag_main).abs() < 1e-4, "{sag_nose} {sag_main}");
        // the static c.g. height: the extended contact less the sag
        let h = main.3 - sag_main;
        let tip_back = (a_m / h).atan().to_degrees();
        // 15 deg or more (the files carry five significant digits: 1e-3 deg)
        assert!((14.99..15.5).contains(&tip_back), "{}: tip-back {tip_back} deg", pkg.display());
        // the lateral turnover angle, by Raymer's construction: the c.g.'s height over its
        // distance to the line from the nose wheel to a main wheel
        let y = main.2.abs();
        let d = a_n * y / ((a_n + a_m).powi(2) + y * y).sqrt();
        let turnover = (h / d).atan().to_degrees();
        assert!(turnover <= 55.0 && turnover > 45.0, "{}: turnover {turnover} deg", pkg.display());
        // the tail strikes no earlier than the lift-off attitude allows (10 deg or more)
        let tail = ac.ground.contacts.iter().find(|c| c.name == "tail_end").unwrap();
        let strike = ((h - tail.position_m.z) / (main.1 - tail.position_m.x)).atan().to_degrees();
        assert!(strike >= 9.99 && strike < tip_back, "{}: tail strike at {strike} deg", pkg.display());
    }
}

#[test]
fn a_taildragger_puts_the_mains_ahead_of_the_cg_and_the_tail_wheel_at_the_tail() {
    let tmp = tempfile::tempdir().unwrap();
    let pkg = made(tmp.path(), "tailwheel", "glider-v7", &["--mass-kg", "2.5", "--gear", "taildragger"]);
    let ac = aircraft(&pkg);
    let ws = wheels(&ac);
    let (tail, main) = (&ws[0], &ws[1]);
    assert_eq!(tail.0, "tail");
    assert!(main.1 > 0.0 && tail.1 < -0.9, "{ws:?}");
    let w = 2.5 * 9.806_65;
    let share = main.1 / (main.1 - tail.1);
    let sag = 0.5 * (1.0 - share) * w / main.4;
    let h = main.3 - sag;
    // three-point attitude 12 deg, the c.g. 20 deg behind the mains there (Raymer: 16-25)
    let three_point = ((h - (tail.3 - share * w / tail.4)) / (main.1 - tail.1)).atan().to_degrees();
    assert!((three_point - 12.0).abs() < 0.05, "{three_point}");
    let behind = (main.1 / h).atan().to_degrees() + three_point;
    assert!((behind - 20.0).abs() < 0.05, "{behind}");
    let o = common::x2c().arg("check").arg(&pkg).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stdout));
}

#[test]
fn the_inertias_are_roskams_radii_of_gyration_on_the_span_and_length() {
    let tmp = tempfile::tempdir().unwrap();
    for (pkg, _) in designs(tmp.path()) {
        let text = std::fs::read_to_string(pkg.join("aircraft.toml")).unwrap();
        let num = |key: &str| -> f64 {
            let l = text.lines().find(|l| l.starts_with(&format!("{key} ="))).unwrap();
            l.split('=').nth(1).unwrap().split('#').next().unwrap().trim().parse().unwrap()
        };
        let (rx, ry, rz, len) = (num("rx"), num("ry"), num("rz"), num("length_m"));
        let ac = aircraft(&pkg);
        let (b, mass) = (ac.reference.span_m, ac.mass.mass_kg());
        // the glider (aspect ratio 12) takes Aeromatic's glider radii; the X-2C (7.8) the
        // single-engine ones
        let ar = b * b / ac.reference.area_m2;
        let expect = if ar >= 10.0 { [0.34, 0.33, 0.47] } else { [0.27, 0.36, 0.42] };
        assert_eq!([rx, ry, rz], expect, "{}", pkg.display());
        let i = ac.mass.inertia_kg_m2();
        let hand =
            [mass * (rx * b / 2.0).powi(2), mass * (ry * len / 2.0).powi(2), mass * (rz * (b + len) / 4.0).powi(2)];
        for k in 0..3 {
            assert!((i[(k, k)] - hand[k]).abs() < 1e-9 * hand[k], "I{k}: {} against {}", i[(k, k)], hand[k]);
        }
        // the length runs from the nose (or the tractor's spinner) to the tail's end
        assert!(len > 1.0 && len < 3.5, "{len}");
    }
}

/// The static thrust at full throttle at the field, from the package's own propulsion model.
fn static_thrust_n(ac: &Aircraft) -> f64 {
    let rho = x2c::atmos::us76(13.0 * 0.3048, x2c::atmos::AltitudeKind::Geometric, 0.0).density_kg_m3;
    match &ac.propulsion {
        Propulsion::Propeller(p) => {
            let w = p.steady_speed_rad_s(1.0, rho, 0.0, 0.0);
            p.propeller.at(rho, 0.0, w / (2.0 * std::f64::consts::PI)).thrust_n
        }
        Propulsion::Thrust { .. } => ac.propulsion.thrust_command_n(1.0, 0.0),
    }
}

#[test]
fn the_sized_propulsion_gives_the_static_thrust_to_weight_asked_for() {
    let tmp = tempfile::tempdir().unwrap();
    // electric (the default), at 0.7 and 0.5; piston; the thrust block
    let cases: [(&str, &[&str], f64); 5] = [
        ("e07", &["--mass-kg", "2.5"], 0.7),
        ("e05", &["--mass-kg", "2.5", "--thrust-to-weight", "0.5"], 0.5),
        ("pusher", &["--mass-kg", "2.5", "--propeller", "pusher"], 0.7),
        ("piston", &["--mass-kg", "3.0", "--propulsion", "piston"], 0.7),
        ("thrust", &["--mass-kg", "2.5", "--propulsion", "thrust"], 0.7),
    ];
    for (name, args, tw) in cases {
        let pkg = made(tmp.path(), name, "glider-v7", args);
        let ac = aircraft(&pkg);
        let t = static_thrust_n(&ac) / (ac.mass.mass_kg() * 9.806_65);
        // the sizing is closed-form; the model finds the shaft's steady speed by bisection on its
        // own motor, battery and propeller table: they must meet to 0.5 %
        assert!((t / tw - 1.0).abs() < 0.005, "{name}: static T/W {t} against {tw}");
    }
    // the X-2C's size: the diameter capped at 0.15 of the span gives its own 18 in
    let pkg = made(tmp.path(), "xawk", "x2c-v7", &["--weight-lbf", "40", "--propeller", "pusher"]);
    let ac = aircraft(&pkg);
    let Propulsion::Propeller(p) = &ac.propulsion else { panic!("a propeller") };
    assert!((p.propeller.diameter_m - 0.15 * 3.048).abs() < 1e-3, "{}", p.propeller.diameter_m);
    assert!(p.position_m.x < 0.0, "a pusher's hub is behind the c.g.");
}

#[test]
fn the_start_is_at_1_3_vs_100_m_above_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    for (pkg, mass) in designs(tmp.path()) {
        let ac = aircraft(&pkg);
        let field = 13.0 * 0.3048;
        let rho = x2c::atmos::us76(field, x2c::atmos::AltitudeKind::Geometric, 0.0).density_kg_m3;
        let vs = (2.0 * mass * 9.806_65 / (rho * ac.reference.area_m2 * 1.35)).sqrt();
        assert!((ac.initial.tas_mps / (1.3 * vs) - 1.0).abs() < 1e-4, "{} {}", ac.initial.tas_mps, vs);
        assert!((ac.initial.altitude_m - field - 100.0).abs() < 0.01, "{}", ac.initial.altitude_m);
    }
}

#[test]
fn bad_input_to_new_tornado_exits_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&["--mass-kg", "0"], "is not positive"),
        (&["--mass-kg", "-2"], "is not positive"),
        (&["--mass-kg", "1000"], "outside 2..2000 N/m^2"),
        (&["--mass-kg", "2.5", "--gear", "bicycle"], "invalid value 'bicycle'"),
        (&["--mass-kg", "2.5", "--thrust-to-weight", "0"], "--thrust-to-weight 0"),
    ];
    for (args, says) in cases {
        let (code, out) = new(tmp.path(), "bad", "glider-v7", args);
        assert_eq!(code, Some(2), "{args:?}: {out}");
        assert!(out.contains(says), "{args:?}: {out}");
        assert!(!tmp.path().join("aircraft/bad").exists(), "{args:?} wrote a package");
    }
    // no mass at all is a usage error
    let (code, out) = new(tmp.path(), "bad", "glider-v7", &[]);
    assert_eq!(code, Some(2), "{out}");
    // a Tornado set whose alpha file has no geometry
    let set = tmp.path().join("nogeo");
    std::fs::create_dir(&set).unwrap();
    let spec = common::SweepSpec {
        sweep_field: "alpha_sweep",
        sweep: common::rad(&[-2.0, 0.0, 2.0, 4.0]),
        pages: 4,
        airspeed: 23.15,
    };
    std::fs::write(set.join("j-Cx_alpha.mat"), common::sweep_file(&spec, |_, _| {})).unwrap();
    let o = common::x2c()
        .current_dir(tmp.path())
        .args(["new", "bad", "--mass-kg", "2.5", "--tornado"])
        .arg(&set)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{out}");
    assert!(out.contains("no usable geometry"), "{out}");
    assert!(!tmp.path().join("aircraft/bad").exists());
    // and an existing package is not replaced without --force
    made(tmp.path(), "twice", "glider-v7", &["--mass-kg", "2.5"]);
    let (code, out) = new(tmp.path(), "twice", "glider-v7", &["--mass-kg", "2.5"]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("pass --force"), "{out}");
    made(tmp.path(), "twice", "glider-v7", &["--mass-kg", "2.6", "--force"]);
}

/// A record's columns by name.
struct Record {
    head: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Record {
    fn read(p: &Path) -> Record {
        let text = std::fs::read_to_string(p).unwrap();
        let mut lines = text.lines();
        let head = lines.next().unwrap().split(',').map(str::to_string).collect();
        let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
        Record { head, rows }
    }
    fn col(&self, name: &str) -> Vec<f64> {
        let k = self.head.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"));
        self.rows.iter().map(|r| r[k]).collect()
    }
}

/// `x2c run PKG --maneuver M` (and `extra`): exit code, output, the record and the events.
fn fly(pkg: &Path, m: &str, extra: &[&str]) -> (Option<i32>, String, Record, String) {
    let dir = pkg.parent().unwrap();
    let (out, ev) = (dir.join(format!("{m}.csv")), dir.join(format!("{m}-events.csv")));
    let o = common::x2c()
        .arg("run")
        .arg(pkg)
        .args(["--maneuver", m, "--force", "--out"])
        .arg(&out)
        .arg("--events")
        .arg(&ev)
        .args(extra)
        .output()
        .unwrap();
    let said = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    (o.status.code(), said, Record::read(&out), std::fs::read_to_string(&ev).unwrap_or_default())
}

#[test]
fn each_new_design_takes_off_flies_the_circuit_stalls_recovers_and_lands_with_no_edit_but_the_mass() {
    let tmp = tempfile::tempdir().unwrap();
    for (pkg, _) in designs(tmp.path()) {
        let ac = aircraft(&pkg);
        let field = ac.initial.field_elevation_m;
        let name = pkg.display().to_string();
        // take-off: lifts off and climbs past 100 ft above the field
        let (code, said, r, events) = fly(&pkg, "takeoff", &[]);
        assert_eq!(code, Some(0), "{name}: {said}");
        assert!(events.contains("lift-off"), "{name}: {events}");
        let top = r.col("alt_m").iter().fold(f64::MIN, |a, &b| a.max(b)) - field;
        assert!(top > 100.0 * 0.3048, "{name}: the take-off climbs to {top:.1} m");
        assert!(said.contains("when_tas_over_vs = 1.1:") && said.contains("amplitude_cl_over_cl_max = 0.8"), "{said}");
        // landing: touches down and stops on the runway
        let (code, said, _, events) = fly(&pkg, "landing", &[]);
        assert_eq!(code, Some(0), "{name}: {said}");
        assert!(events.contains("touchdown") && events.contains("stopped"), "{name}: {events}");
        assert!(!said.contains("never held"), "{name}: {said}");
        // stall: passes CL_max's angle, and is back below it within 5 s of the recovery
        let (code, said, r, _) = fly(&pkg, "stall", &[]);
        assert_eq!(code, Some(0), "{name}: {said}");
        let stall = x2c::sim::analysis::stall::lift_peak(&ac.aero, true).0.to_degrees();
        let (t, alpha) = (r.col("t_s"), r.col("alpha_deg"));
        let first =
            alpha.iter().position(|&a| a > stall).unwrap_or_else(|| panic!("{name}: never past {stall:.1} deg"));
        let below = (first..alpha.len()).find(|&k| alpha[k] < stall && t[k] > t[first] + 0.5).unwrap();
        assert!(
            t[below] - t[first] < 5.0,
            "{name}: past the stall at {:.2} s, below it at {:.2} s",
            t[first],
            t[below]
        );
        // the circuit, with the SAS: no crash, and back within 50 m of the circuit's height (the
        // height where it levels off, at 16 s) after its four turns
        let (code, said, r, _) = fly(&pkg, "circuit", &["--sas"]);
        assert_eq!(code, Some(0), "{name}: {said}");
        let (t, alt) = (r.col("t_s"), r.col("alt_m"));
        let level = alt[t.iter().position(|&x| x >= 16.0).unwrap()];
        let end = *alt.last().unwrap();
        assert!(
            (end - level).abs() < 50.0 && level - field > 10.0,
            "{name}: the circuit levels at {level:.1} m, ends at {end:.1} m"
        );
        // the doublets: within +-30 deg of pitch and bank
        for m in ["pitch-doublet", "roll-doublet"] {
            let (code, said, r, _) = fly(&pkg, m, &[]);
            assert_eq!(code, Some(0), "{name} {m}: {said}");
            for c in ["theta_deg", "phi_deg"] {
                let worst = r.col(c).iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
                assert!(worst < 30.0, "{name} {m}: |{c}| reaches {worst:.1}");
            }
        }
    }
}

#[test]
fn a_condition_that_never_holds_is_reported_by_name_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let pkg = made(tmp.path(), "glider", "glider-v7", &["--mass-kg", "2.5"]);
    // five seconds of the landing: the flare height and touchdown are never reached
    let (code, said, _, _) = fly(&pkg, "landing", &["--duration", "5"]);
    assert_eq!(code, Some(0), "{said}");
    for (line, cond) in
        [(14, "when_agl_ft = 5"), (21, "when_agl_ft = 5"), (28, "when = \"touchdown\""), (35, "when = \"touchdown\"")]
    {
        assert!(
            said.contains(&format!("warning: landing, line {line}: the condition `{cond}` never held")),
            "line {line}:\n{said}"
        );
    }
    // the whole landing: every condition held, and nothing is reported
    let (_, said, _, _) = fly(&pkg, "landing", &[]);
    assert!(!said.contains("never held"), "{said}");
}
