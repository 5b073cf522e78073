//! Tool time of the newcomer's chain (docs/new-aircraft.md): new, import, cd0, check, trim, a
//! doublet run, plot, on the X-2C-like Tornado set (fixtures/tornado/x2c-v6); and the short
//! path on the motor-glider's set (fixtures/tornado/glider-v7): `new --tornado` (the airframe
//! derived), check and the take-off. Each target is <= 2 s in all, against the thesis's twenty
//! minutes. Each figure is the best of 5 runs of the release binary, process start included.
//! `cargo bench --bench newcomer`.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn main() {
    let exe = env!("CARGO_BIN_EXE_x2c");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/tornado/x2c-v6");
    let steps: [(&str, Vec<String>); 7] = [
        ("new", vec!["new".into(), "myplane".into()]),
        ("import", vec!["import".into(), "tornado-output/myplane".into(), "--out".into(), "aircraft/myplane".into()]),
        (
            "cd0",
            vec![
                "cd0".into(),
                "--geometry".into(),
                "aircraft/myplane/geometry.toml".into(),
                "--write".into(),
                "aircraft/myplane".into(),
            ],
        ),
        ("check", vec!["check".into(), "aircraft/myplane".into()]),
        (
            "trim",
            vec![
                "trim".into(),
                "aircraft/myplane".into(),
                "--tas-kts".into(),
                "45".into(),
                "--alt-ft".into(),
                "500".into(),
            ],
        ),
        (
            "run",
            vec![
                "run".into(),
                "aircraft/myplane".into(),
                "--maneuver".into(),
                "elevator-doublet".into(),
                "--out".into(),
                "doublet.csv".into(),
            ],
        ),
        ("plot", vec!["plot".into(), "doublet.csv".into(), "--out".into(), "plots".into()]),
    ];
    let mut best = vec![Duration::MAX; steps.len()];
    for _ in 0..5 {
        let dir = tempfile::tempdir().expect("temp dir");
        let tor = dir.path().join("tornado-output/myplane");
        std::fs::create_dir_all(&tor).expect("mkdir");
        for e in std::fs::read_dir(&fixtures).expect("fixtures") {
            let p = e.expect("entry").path();
            let name = p.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
            if let Some(rest) = name.strip_prefix("x2c-") {
                std::fs::copy(&p, tor.join(format!("myplane-{rest}"))).expect("copy");
            }
        }
        for (i, (name, args)) in steps.iter().enumerate() {
            let t = Instant::now();
            let out = Command::new(exe).args(args).current_dir(dir.path()).output().expect("run x2c");
            let dt = t.elapsed();
            assert!(out.status.success(), "{name} failed: {}", String::from_utf8_lossy(&out.stderr));
            best[i] = best[i].min(dt);
        }
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mut total = Duration::ZERO;
    for ((name, _), d) in steps.iter().zip(&best) {
        println!("FIGURE newcomer_{name}_ms {:.1}", ms(*d));
        total += *d;
    }
    println!("FIGURE newcomer_total_ms {:.1} (target <= 2000)", ms(total));
    short_path(exe);
}

/// `new --tornado`, check and the take-off on the glider's set.
fn short_path(exe: &str) {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/tornado/glider-v7");
    let words = |s: &str| s.split_whitespace().map(str::to_string).collect::<Vec<_>>();
    let steps = [
        ("new_tornado", words("new glider --tornado tornado-output/glider --mass-kg 2.5")),
        ("check", words("check aircraft/glider")),
        ("takeoff", words("run aircraft/glider --maneuver takeoff --out takeoff.csv")),
    ];
    let mut best = vec![Duration::MAX; steps.len()];
    for _ in 0..5 {
        let dir = tempfile::tempdir().expect("temp dir");
        let tor = dir.path().join("tornado-output/glider");
        std::fs::create_dir_all(&tor).expect("mkdir");
        for e in std::fs::read_dir(&fixtures).expect("fixtures") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "mat") {
                std::fs::copy(&p, tor.join(p.file_name().expect("name"))).expect("copy");
            }
        }
        for (i, (name, args)) in steps.iter().enumerate() {
            let t = Instant::now();
            let out = Command::new(exe).args(args).current_dir(dir.path()).output().expect("run x2c");
            let dt = t.elapsed();
            assert!(out.status.success(), "{name} failed: {}", String::from_utf8_lossy(&out.stderr));
            best[i] = best[i].min(dt);
        }
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mut total = Duration::ZERO;
    for ((name, _), d) in steps.iter().zip(&best) {
        println!("FIGURE newcomer_short_{name}_ms {:.1}", ms(*d));
        total += *d;
    }
    println!("FIGURE newcomer_short_total_ms {:.1} (new --tornado + check + takeoff; target <= 2000)", ms(total));
}
