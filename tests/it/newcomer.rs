//! The newcomer's path, end to end: docs/new-aircraft.md followed exactly as written on a copy
//! of ../shared/tornado/x2c-v6 (files renamed `x2c-` -> `myplane-`) and, for the short path
//! (`x2c new --tornado`, on two designs), of the glider's set: new, import, cd0, check,
//! trim, a doublet run, plot, fly, a take-off and a landing, a stall, the propeller and `x2c perf`,
//! turbulence, a gust and a Monte-Carlo batch, its shards merged and a Slurm job array.
//! Every `sh` block's commands are run in order in a temporary
//! directory; every line of the `text` block after it (but `...`) must appear in the output.
//! Then the results are checked for sense.

use crate::common;

use std::path::Path;

/// (commands, expected lines) in document order.
fn tutorial() -> Vec<(Vec<String>, Vec<String>)> {
    let doc = std::fs::read_to_string(common::repo("docs/new-aircraft.md")).unwrap();
    let mut steps: Vec<(Vec<String>, Vec<String>)> = Vec::new();
    let mut block: Option<(String, Vec<String>)> = None;
    for line in doc.lines() {
        match &mut block {
            None => {
                if let Some(lang) = line.strip_prefix("```") {
                    block = Some((lang.trim().to_string(), Vec::new()));
                }
            }
            Some((lang, lines)) => {
                if line.starts_with("```") {
                    match lang.as_str() {
                        "sh" => steps.push((std::mem::take(lines), Vec::new())),
                        "text" => {
                            let last = steps.last_mut().expect("a text block follows a sh block");
                            last.1 = std::mem::take(lines);
                        }
                        _ => {}
                    }
                    block = None;
                } else {
                    lines.push(line.to_string());
                }
            }
        }
    }
    steps
}

fn copy_tornado_set(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if let Some(rest) = name.strip_prefix("x2c-") {
            std::fs::copy(&p, to.join(format!("myplane-{rest}"))).unwrap();
        }
    }
}

/// The tutorial package's `[aero.stall] cl_max` and its angle of CL_max \[deg\].
fn pkg_stall(d: &Path) -> (f64, f64) {
    let pkg = x2c::package::Package::load(&d.join("aircraft/myplane")).unwrap();
    let cl_max = *pkg.file.aero.stall.as_ref().unwrap().get_ref().cl_max.as_ref().unwrap().get_ref();
    let r = x2c::sim::analysis::stall::StallReport::of(&pkg.aircraft().unwrap().aero).unwrap();
    (cl_max, r.alpha_cl_max_rad.to_degrees())
}

#[test]
fn the_tutorial_as_written_gives_the_documented_result() {
    let Some(v6) = common::shared("tornado/x2c-v6") else { return };
    let dir = tempfile::tempdir().unwrap();
    copy_tornado_set(&v6, &dir.path().join("tornado-output/myplane"));
    // the short path's second design, the motor-glider, its files as they are
    let glider = dir.path().join("tornado-output/glider");
    std::fs::create_dir_all(&glider).unwrap();
    for e in std::fs::read_dir(common::repo("fixtures/tornado/glider-v7")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "mat") {
            std::fs::copy(&p, glider.join(p.file_name().unwrap())).unwrap();
        }
    }
    let steps = tutorial();
    let commands: usize = steps.iter().map(|s| s.0.len()).sum();
    assert!(commands >= 8, "the tutorial lost its commands: {steps:?}");
    for (cmds, expected) in &steps {
        let mut output = String::new();
        for c in cmds {
            let words: Vec<&str> = c.split_whitespace().collect();
            assert_eq!(words.first(), Some(&"x2c"), "tutorial commands start with x2c: {c}");
            let out = common::x2c()
                .args(&words[1..])
                .current_dir(dir.path())
                .stdin(std::process::Stdio::null())
                .output()
                .unwrap();
            let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
            assert!(out.status.success(), "`{c}` failed ({:?}):\n{text}", out.status.code());
            output.push_str(&text);
        }
        let got: Vec<&str> = output.lines().map(str::trim_end).collect();
        for want in expected.iter().filter(|l| l.trim() != "...") {
            assert!(
                got.contains(&want.trim_end()),
                "after {cmds:?} the tutorial shows\n  {want}\nbut the output was:\n{output}"
            );
        }
    }
    // and the results make sense: the short path's flights on both designs
    let d = dir.path();
    for (name, field_ft) in [("glider", 13.0), ("xawk", 13.0)] {
        let to = common::read_columns(&d.join(format!("{name}-takeoff.csv")));
        assert!(to["agl_ft"].iter().any(|h| *h > 100.0), "{name}: the take-off climbs through 100 ft");
        let ld = common::read_columns(&d.join(format!("{name}-landing.csv")));
        assert!(*ld["tas_kts"].last().unwrap() < 0.05 && ld["alt_ft"].last().unwrap() - field_ft < 2.0, "{name} lands");
    }
    let pkg = x2c::package::Package::load(&d.join("aircraft/myplane")).unwrap();
    let ac = pkg.aircraft().unwrap();
    assert_eq!(ac.name, "myplane");
    let cd0 = pkg.cd0().unwrap();
    assert!((0.02..0.05).contains(&cd0), "CD0 {cd0}");
    let run = common::read_columns(&d.join("doublet.csv"));
    let q = &run["q_dps"];
    let (qmin, qmax) = q.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(qmax > 5.0 && qmin < -5.0, "the doublet pitches both ways: {qmin} {qmax}");
    let tas = run["tas_kts"].last().unwrap();
    assert!((35.0..55.0).contains(tas), "final TAS {tas}");
    for f in ["velocity_altitude", "incidence", "euler_angles", "longitudinal", "lateral", "directional"] {
        let p = d.join(format!("plots/{f}.png"));
        assert!(std::fs::metadata(&p).map(|m| m.len() > 10_000).unwrap_or(false), "{}", p.display());
    }
    let fly = common::read_columns(&d.join("flight.csv"));
    assert_eq!(fly["t_s"].len(), 1201);
    let phi = &fly["phi_deg"];
    assert!(phi.iter().any(|p| p.abs() > 5.0), "the aileron doublet rolls the aircraft");
    // the take-off starts on three wheels and climbs through 100 ft; the landing ends at rest
    let to = common::read_columns(&d.join("takeoff.csv"));
    assert_eq!(to["on_ground"][0], 3.0);
    assert!(to["agl_ft"].iter().any(|h| *h > 100.0), "the take-off climbs through 100 ft");
    assert_eq!(to["event_code"].iter().filter(|c| **c == 2.0).count(), 1, "one lift-off");
    let ld = common::read_columns(&d.join("landing.csv"));
    assert!(*ld["tas_kts"].last().unwrap() < 0.05 && *ld["on_ground"].last().unwrap() == 3.0);
    let events = std::fs::read_to_string(d.join("takeoff-events.csv")).unwrap();
    assert!(events.contains(",2,\"lift-off at t = "), "{events}");
    // the stall: CL_max written, the polar drawn, the wing breaks and alpha goes past it
    let stall = pkg_stall(d);
    assert!((stall.0 - 1.35).abs() < 1e-9, "cl_max {}", stall.0);
    for f in ["polar", "polar_stall"] {
        let p = d.join(format!("polar-plots/{f}.png"));
        assert!(std::fs::metadata(&p).map(|m| m.len() > 10_000).unwrap_or(false), "{}", p.display());
    }
    let st = common::read_columns(&d.join("stall.csv"));
    let alpha_max = st["alpha_deg"].iter().fold(0.0f64, |m, a| m.max(*a));
    assert!(alpha_max > stall.1 + 10.0, "the stall manoeuvre goes well past CL_max's angle: {alpha_max}");
    // the moving air: its figures, the gust run's record, the Monte-Carlo summary and its replay
    for f in ["air_velocity", "air_rotation", "air_wind"] {
        let p = d.join(format!("air-plots/{f}.png"));
        assert!(std::fs::metadata(&p).map(|m| m.len() > 10_000).unwrap_or(false), "{}", p.display());
    }
    let gust = common::read_columns(&d.join("gust.csv"));
    assert!(gust["wind_down_mps"].iter().any(|w| *w < -2.5), "the 10 ft/s up-gust is in the record");
    let mc = std::fs::read_to_string(d.join("mc.csv")).unwrap();
    assert_eq!(mc.lines().count(), 42, "the tag, the header and 40 runs");
    let row = mc.lines().find(|l| l.split(',').nth(1) == Some("doublet#7")).unwrap();
    let final_alt: f64 = row.split(',').nth(5).unwrap().parse().unwrap();
    let replay = common::read_columns(&d.join("doublet-7.csv"));
    assert_eq!(*replay["alt_ft"].last().unwrap(), final_alt, "the replay ends where the summary says");
    assert!(d.join("mc-stats.csv").exists());
    // the two shards merged are the unsharded study, byte for byte, and so are the statistics
    assert_eq!(std::fs::read(d.join("merged.csv")).unwrap(), mc.as_bytes());
    assert_eq!(std::fs::read(d.join("merged-stats.csv")).unwrap(), std::fs::read(d.join("mc-stats.csv")).unwrap());
    for f in ["array.sh", "merge.sh", "submit.sh"] {
        assert!(d.join("cluster").join(f).is_file(), "{f}");
    }
    for f in ["ground_height_speed", "ground_pitch_controls", "gear_loads"] {
        let p = d.join(format!("ground-plots/{f}.png"));
        assert!(std::fs::metadata(&p).map(|m| m.len() > 10_000).unwrap_or(false), "{}", p.display());
    }
}

#[test]
fn new_refuses_to_overwrite_and_checks_the_name() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| common::x2c().args(args).current_dir(dir.path()).output().unwrap();
    assert!(run(&["new", "demo"]).status.success());
    let toml = dir.path().join("aircraft/demo/aircraft.toml");
    std::fs::write(&toml, "# my edits\n").unwrap();
    let again = run(&["new", "demo"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&toml).unwrap(), "# my edits\n");
    assert!(run(&["new", "demo", "--force"]).status.success());
    assert!(std::fs::read_to_string(&toml).unwrap().contains("name = \"demo\""));
    for bad in ["../escape", "a b", ""] {
        let o = run(&["new", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
    // the templates are valid as they stand: the scaffold's geometry gives a CD0
    let o = run(&["cd0", "--geometry", "aircraft/demo/geometry.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // and importing into a real package still needs --force
    let Some(v6) = common::shared("tornado/x2c-v6") else { return };
    let import = || {
        common::x2c()
            .args(["import"])
            .arg(&v6)
            .args(["--out", "aircraft/demo"])
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    let o = import();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = import();
    assert_eq!(o.status.code(), Some(2));
}
