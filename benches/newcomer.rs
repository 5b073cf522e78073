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
    time_chain(
        exe,
        &fixtures,
        "myplane",
        &|name| name.strip_prefix("x2c-").map(|r| format!("myplane-{r}")),
        &steps,
        "newcomer",
        "target <= 2000",
    );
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
    let mat = |name: &str| name.ends_with(".mat").then(|| name.to_string());
    time_chain(
        exe,
        &fixtures,
        "glider",
        &mat,
        &steps,
        "newcomer_short",
        "new --tornado + check + takeoff; target <= 2000",
    );
}

/// Times `steps` (name, arguments) in a fresh directory holding `tornado-output/SET` (the
/// `fixtures` files that `rename` keeps, under the names it gives), the best of 5 runs each,
/// and prints a `FIGURE PREFIX_NAME_ms` line for each and their total.
fn time_chain(
    exe: &str,
    fixtures: &Path,
    set: &str,
    rename: &dyn Fn(&str) -> Option<String>,
    steps: &[(&str, Vec<String>)],
    prefix: &str,
    note: &str,
) {
    let mut best = vec![Duration::MAX; steps.len()];
    for _ in 0..5 {
        let dir = tempfile::tempdir().expect("temp dir");
        let tor = dir.path().join("tornado-output").join(set);
        std::fs::create_dir_all(&tor).expect("mkdir");
        for e in std::fs::read_dir(fixtures).expect("fixtures") {
            let p = e.expect("entry").path();
            let name = p.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
            if let Some(to) = rename(&name) {
                std::fs::copy(&p, tor.join(to)).expect("copy");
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
        println!("FIGURE {prefix}_{name}_ms {:.1}", ms(*d));
        total += *d;
    }
    println!("FIGURE {prefix}_total_ms {:.1} ({note})", ms(total));
}
