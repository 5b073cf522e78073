//! `x2c check` reviews the design, not only the file: each finding is shown on a package that
//! has the defect and on one that does not (issue 26, item 3).

use crate::common;

use std::path::Path;

/// `x2c check` of the package in `dir`: its exit code and what it printed.
fn check(dir: &Path) -> (Option<i32>, String) {
    let o = common::x2c().arg("check").arg(dir).output().unwrap();
    (o.status.code(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

/// The shipped package with its `[initial] h0_ft = 500.0` line replaced by `line` (its field
/// is at 13 ft).
fn with_initial(dir: &Path, line: &str) -> std::path::PathBuf {
    let p = common::scratch_package(dir);
    let toml = p.join("aircraft.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("\nh0_ft = 500.0\n"), "the shipped package's h0_ft moved");
    std::fs::write(&toml, text.replacen("\nh0_ft = 500.0\n", &format!("\n{line}\n"), 1)).unwrap();
    p
}

/// The shipped package with `[initial] h0_ft` set to `h0_ft`.
fn with_h0(dir: &Path, h0_ft: f64) -> std::path::PathBuf {
    with_initial(dir, &format!("h0_ft = {h0_ft:?}"))
}

/// The height the finding's help asks for: the number after "to at least", with its unit.
fn asked(out: &str) -> (f64, String) {
    let rest = out.split("to at least ").nth(1).expect("the help's height");
    let mut words = rest.split_whitespace();
    (words.next().unwrap().parse().unwrap(), words.next().unwrap().to_string())
}

#[test]
fn a_start_below_the_field_or_inside_the_gear_fails_check_by_key_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    // the c.g. half a foot above the field: the main wheels (1.0 ft below it) are in the ground
    let p = with_h0(&tmp.path().join("low"), 13.5);
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    let line =
        std::fs::read_to_string(p.join("aircraft.toml")).unwrap().lines().position(|l| l.starts_with("h0_ft")).unwrap()
            + 1;
    assert!(out.contains(&format!("error[start-in-ground] aircraft.toml:{line}:")), "{out}");
    assert!(out.contains("contact `left_main` 0.50 ft (0.152 m) under it"), "{out}");
    assert!(out.contains("raise [initial] h0_ft to at least 14.0 ft"), "{out}");
    // the key as the user wrote it, in its unit; the height asked for is enough
    let p = with_initial(&tmp.path().join("metres"), "h0_m = 4.0");
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("[initial] h0_m: the start is") && out.contains("raise [initial] h0_m to at least"), "{out}");
    let (h, unit) = asked(&out);
    assert_eq!(unit, "m", "{out}");
    let (code, out) = check(&with_initial(&tmp.path().join("metres-fixed"), &format!("h0_m = {h:?}")));
    assert!(!out.contains("start-in-ground") && code == Some(0), "h0_m = {h}:\n{out}");
    // below sea level and the field: the same finding
    let (code, out) = check(&with_h0(&tmp.path().join("under"), -20.0));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("start-in-ground"), "{out}");
}

#[test]
fn a_start_above_the_gear_passes_the_start_check() {
    let tmp = tempfile::tempdir().unwrap();
    // at the height the finding asks for, and the shipped 500 ft: no finding
    for h0 in [14.0, 500.0] {
        let (code, out) = check(&with_h0(&tmp.path().join(format!("h{h0}")), h0));
        assert!(!out.contains("start-in-ground"), "h0_ft = {h0}:\n{out}");
        assert_eq!(code, Some(0), "h0_ft = {h0}:\n{out}");
    }
    // a package with no contact points (the Navion's derivatives, at h0 = 0) has no ground to start in
    let (code, out) = check(&common::repo("aircraft/navion"));
    assert!(!out.contains("start-in-ground"), "{out}");
    assert_eq!(code, Some(0), "{out}");
}

/// The shipped package with each `(from, to)` replaced once in its aircraft.toml.
fn edited(dir: &Path, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let p = common::scratch_package(dir);
    // with its geometry, for the findings that compare the airframe with it
    std::fs::copy(common::repo("aircraft/x2c/surfaces.toml"), p.join("surfaces.toml")).unwrap();
    let toml = p.join("aircraft.toml");
    let mut text = std::fs::read_to_string(&toml).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "the shipped package lost `{from}`");
        text = text.replacen(from, to, 1);
    }
    std::fs::write(&toml, text).unwrap();
    p
}

/// The line of aircraft.toml in `pkg` that starts with `prefix` (1-based).
fn line_of(pkg: &Path, prefix: &str) -> usize {
    let text = std::fs::read_to_string(pkg.join("aircraft.toml")).unwrap();
    text.lines().position(|l| l.starts_with(prefix)).unwrap() + 1
}

/// A package derived from the glider's Tornado set with `args`.
fn glider(dir: &Path, name: &str, args: &[&str]) -> std::path::PathBuf {
    let o = common::x2c()
        .current_dir(dir)
        .args(["new", name, "--tornado"])
        .arg(common::repo("fixtures/tornado/glider-v7"))
        .args(["--mass-kg", "2.5"])
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir.join("aircraft").join(name)
}

/// The review's findings, none of which the shipped X-2C or a derived design has.
const FINDINGS: [&str; 10] = [
    "gear-tip-back",
    "gear-nose-over",
    "gear-turnover",
    "propeller-clearance",
    "structure-off-geometry",
    "wing-tip-uncovered",
    "wing-loading",
    "no-trim",
    "static-thrust",
    "battery-endurance",
];

#[test]
fn the_shipped_and_derived_designs_have_none_of_the_design_findings() {
    let tmp = tempfile::tempdir().unwrap();
    let packages = [
        common::scratch_package(&tmp.path().join("x2c")),
        glider(tmp.path(), "tricycle", &[]),
        glider(tmp.path(), "tailwheel", &["--gear", "taildragger"]),
        glider(tmp.path(), "pusher", &["--propeller", "pusher"]),
    ];
    for p in packages {
        let (code, out) = check(&p);
        assert_eq!(code, Some(0), "{}:\n{out}", p.display());
        for f in FINDINGS.iter().chain(&["template-value", "start-in-ground"]) {
            assert!(!out.contains(&format!("[{f}]")), "{}: {f}\n{out}", p.display());
        }
    }
}

#[test]
fn the_gear_that_does_not_hold_the_cg_up_fails_check_by_key_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    // the mains 2 cm behind the c.g.: a tip-back of 3.8 deg
    let p = edited(
        &tmp.path().join("tip"),
        &[
            ("position_m = [-0.124, -0.3, 0.3]", "position_m = [-0.02, -0.3, 0.3]"),
            ("position_m = [-0.124, 0.3, 0.3]", "position_m = [-0.02, 0.3, 0.3]"),
        ],
    );
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    let line = line_of(&p, "position_m = [-0.02, -0.3");
    assert!(out.contains(&format!("error[gear-tip-back] aircraft.toml:{line}:")), "{out}");
    assert!(
        out.contains("below 15 deg (Raymer 11.2)") && out.contains("move the main wheels aft to x = -0.0"),
        "{out}"
    );
    // a 10 cm track: the aircraft rolls over in a turn
    let p = edited(
        &tmp.path().join("track"),
        &[
            ("position_m = [-0.124, -0.3, 0.3]", "position_m = [-0.124, -0.05, 0.3]"),
            ("position_m = [-0.124, 0.3, 0.3]", "position_m = [-0.124, 0.05, 0.3]"),
        ],
    );
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("error[gear-turnover]") && out.contains("widen the track to"), "{out}");
    // a taildragger whose mains are moved back near the c.g. noses over
    let p = glider(tmp.path(), "nose-over", &["--gear", "taildragger"]);
    let toml = p.join("aircraft.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let ac = x2c::package::Package::load(&p).unwrap().aircraft().unwrap();
    let left = ac.ground.contacts.iter().find(|c| c.name == "left_main").unwrap().position_m;
    let was = format!("position_m = [{:?}, {:?}, {:?}]", left.x, left.y, left.z);
    assert!(text.contains(&was), "{was}");
    let right = format!("position_m = [{:?}, {:?}, {:?}]", left.x, -left.y, left.z);
    let text = text.replacen(&was, &format!("position_m = [0.0, {:?}, {:?}]", left.y, left.z), 1);
    let text = text.replacen(&right, &format!("position_m = [0.0, {:?}, {:?}]", -left.y, left.z), 1);
    std::fs::write(&toml, text).unwrap();
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("error[gear-nose-over]") && out.contains("move the main wheels forward"), "{out}");
}

#[test]
fn a_propeller_too_big_for_its_gear_fails_check() {
    let tmp = tempfile::tempdir().unwrap();
    // the X-2C's 18 in pusher at 30 in reaches below its wheels
    let p = edited(&tmp.path().join("prop"), &[("diameter_in = 18.0", "diameter_in = 30.0")]);
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    let line = line_of(&p, "diameter_in = 30.0");
    assert!(out.contains(&format!("error[propeller-clearance] aircraft.toml:{line}:")), "{out}");
    assert!(out.contains("9 % of its diameter"), "{out}");
}

#[test]
fn structural_points_off_the_geometry_and_uncovered_tips_fail_check() {
    let tmp = tempfile::tempdir().unwrap();
    // a wing-tip point a metre beyond the X-2C's tip
    let p = edited(
        &tmp.path().join("off"),
        &[("position_m = [0.0, -1.524, -0.051]", "position_m = [0.0, -2.524, -0.051]")],
    );
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    let line = line_of(&p, "position_m = [0.0, -2.524");
    assert!(out.contains(&format!("error[structure-off-geometry] aircraft.toml:{line}:")), "{out}");
    // and the left tip has no point left near it
    assert!(out.contains("error[wing-tip-uncovered]") && out.contains("left wing tip"), "{out}");
    // the case: the X-2C's template on another design's Tornado set (its boom tails)
    let d = tmp.path().join("tmpl");
    std::fs::create_dir_all(&d).unwrap();
    let run = |args: &[&str]| common::x2c().current_dir(&d).args(args).output().unwrap();
    assert!(run(&["new", "trainer"]).status.success());
    let set = common::repo("fixtures/tornado/glider-v7");
    // the import writes it, and its own check already exits 1 on the findings
    let o = run(&["import", set.to_str().unwrap(), "--out", "aircraft/trainer"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stdout));
    assert!(String::from_utf8_lossy(&o.stdout).contains("error[structure-off-geometry]"));
    let (code, out) = check(&d.join("aircraft/trainer"));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("error[structure-off-geometry]") && out.contains("`left_boom_tail`"), "{out}");
    assert!(out.contains("error[template-value]") && out.contains("weight_lbf = 40.0 is the X-2C template's"), "{out}");
}

#[test]
fn an_implausible_wing_loading_fails_check_with_the_masses_that_fit() {
    let tmp = tempfile::tempdir().unwrap();
    // 0.4 lbf on the X-2C's 12 ft^2: 1.6 N/m^2, lighter than any free-flight model (a heavy one
    // is refused before, its trim CL above CL_max)
    let p = edited(&tmp.path().join("light"), &[("weight_lbf = 40.0", "weight_lbf = 0.4")]);
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains(&format!("error[wing-loading] aircraft.toml:{}:", line_of(&p, "weight_lbf = 0.4"))), "{out}");
    assert!(out.contains("fit this wing"), "{out}");
}

#[test]
fn a_start_that_does_not_trim_fails_check_with_the_speeds_that_do() {
    let tmp = tempfile::tempdir().unwrap();
    // 150 kt is beyond the X-2C's top speed
    let p = edited(&tmp.path().join("fast"), &[("tas0_kts = 45.0", "tas0_kts = 150.0")]);
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains(&format!("error[no-trim] aircraft.toml:{}:", line_of(&p, "tas0_kts = 150.0"))), "{out}");
    assert!(out.contains("it trims level from") && out.contains("set [initial] tas0_kts within that range"), "{out}");
}

#[test]
fn too_little_static_thrust_and_a_short_battery_fail_check() {
    let tmp = tempfile::tempdir().unwrap();
    let p = glider(tmp.path(), "weak", &["--thrust-to-weight", "0.15"]);
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("error[static-thrust]") && out.contains("0.15 of the weight"), "{out}");
    // the derived pack cut to 50 mAh lasts under 2 minutes at the start's speed
    let p = glider(tmp.path(), "short", &[]);
    let toml = p.join("aircraft.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let line = text.lines().find(|l| l.starts_with("capacity_mah")).unwrap().to_string();
    std::fs::write(&toml, text.replacen(&line, "capacity_mah = 50.0", 1)).unwrap();
    let (code, out) = check(&p);
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.contains(&format!("error[battery-endurance] aircraft.toml:{}:", line_of(&p, "capacity_mah = 50.0"))),
        "{out}"
    );
    assert!(out.contains("under the 2 minutes"), "{out}");
}
