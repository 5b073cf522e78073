//! `surfaces.toml`: the lifting surfaces of the Tornado geometry, kept by `x2c import` for the
//! 3-D model. Body axes from the moment reference point (x forward, y right, z down, m), angles
//! in degrees. Each partition runs from its root chord to its tip chord, both streamwise: its
//! span along the dihedral, its tip chord `taper` times its root chord, its quarter-chord line
//! swept aft by `sweep_deg`, its tip raised by `dihedral_deg`, twisted nose up about the local
//! quarter chord by `twist_deg` (root, tip), with a trailing-edge flap of
//! `flap_chord_fraction` of the local chord over its whole span when it has one. The next
//! partition starts at this one's (untwisted) tip leading edge. A `symmetric` surface is
//! mirrored in the plane of symmetry (y = 0).

use super::PackageError;
use serde::Deserialize;
use std::fmt::Write;
use std::path::Path;
use toml::Spanned;
pub use tornado::{Flap, Partition, Surface};

/// The file's name in a package.
pub const SURFACES_TOML: &str = "surfaces.toml";

/// The most surfaces, and partitions per surface, a file may hold.
pub const MAX_SURFACES: usize = 64;

/// The text of `surfaces.toml` for `surfaces` of the Tornado geometry `name`.
pub fn surfaces_toml(name: &str, surfaces: &[Surface]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# The lifting surfaces of the Tornado geometry `{name}` (its geo), written by x2c import");
    let _ = writeln!(s, "# for the 3-D model (x2c export flightgear). Body axes from the moment reference point:");
    let _ = writeln!(s, "# x forward, y right, z down. A partition: span along the dihedral, tip chord = taper x");
    let _ = writeln!(s, "# root chord, quarter chord swept aft by sweep_deg, tip raised by dihedral_deg, twisted");
    let _ = writeln!(s, "# nose up about the quarter chord (root, tip); a flap is the trailing-edge fraction of the");
    let _ = writeln!(s, "# chord over the whole partition, deflected alike on both halves or opposite.");
    let _ = writeln!(s, "format_version = 1");
    for (k, w) in surfaces.iter().enumerate() {
        let _ = writeln!(s, "\n[[surface]]  # Tornado's wing {}", k + 1);
        let _ = writeln!(s, "symmetric = {}", w.symmetric);
        let _ = writeln!(s, "apex_m = [{:?}, {:?}, {:?}]", w.apex_m[0], w.apex_m[1], w.apex_m[2]);
        let _ = writeln!(s, "root_chord_m = {:?}", w.root_chord_m);
        for p in &w.partitions {
            let _ = writeln!(s, "\n[[surface.partition]]");
            let _ = writeln!(s, "span_m = {:?}", p.span_m);
            let _ = writeln!(s, "taper = {:?}", p.taper);
            let _ = writeln!(s, "sweep_deg = {:?}", p.sweep_rad.to_degrees());
            let _ = writeln!(s, "dihedral_deg = {:?}", p.dihedral_rad.to_degrees());
            let _ = writeln!(s, "twist_deg = [{:?}, {:?}]", p.twist_rad[0].to_degrees(), p.twist_rad[1].to_degrees());
            let _ = writeln!(s, "airfoil = [{:?}, {:?}]", p.airfoil[0], p.airfoil[1]);
            if let Some(f) = &p.flap {
                let _ = writeln!(s, "flap_chord_fraction = {:?}", f.chord_fraction);
                let _ = writeln!(s, "flap = \"{}\"", if f.symmetric { "symmetric" } else { "antisymmetric" });
            }
        }
    }
    s
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileForm {
    format_version: Spanned<i64>,
    #[serde(default)]
    surface: Vec<Spanned<SurfaceForm>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfaceForm {
    symmetric: bool,
    apex_m: Spanned<[f64; 3]>,
    root_chord_m: Spanned<f64>,
    partition: Vec<Spanned<PartitionForm>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PartitionForm {
    span_m: Spanned<f64>,
    taper: Spanned<f64>,
    sweep_deg: Spanned<f64>,
    dihedral_deg: Spanned<f64>,
    twist_deg: Spanned<[f64; 2]>,
    airfoil: [String; 2],
    flap_chord_fraction: Option<Spanned<f64>>,
    flap: Option<Spanned<FlapKind>>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum FlapKind {
    Symmetric,
    Antisymmetric,
}

/// Parses and checks the text of a `surfaces.toml` at `path`: every error names the key and its
/// line, and what Tornado itself would refuse (a chord, span or taper that is not positive, a
/// sweep of 89 deg or more, a non-finite number, a flap chord outside 0..1) is refused.
pub fn parse(path: &Path, text: &str) -> Result<Vec<Surface>, PackageError> {
    let line_col = |offset: usize| {
        let before = text.get(..offset).unwrap_or(text);
        let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
        let col = before.rfind('\n').map_or(before.len(), |n| before.len() - n - 1) + 1;
        (line, col)
    };
    let bad = |span: std::ops::Range<usize>, message: String| PackageError::Toml {
        path: path.to_path_buf(),
        line_col: Some(line_col(span.start)),
        message,
    };
    let form: FileForm = toml::from_str(text).map_err(|e| PackageError::Toml {
        path: path.to_path_buf(),
        line_col: e.span().map(|s| line_col(s.start)),
        message: e.message().to_string(),
    })?;
    if *form.format_version.get_ref() != 1 {
        return Err(bad(
            form.format_version.span(),
            format!("format_version {}: this x2c reads 1", form.format_version.get_ref()),
        ));
    }
    if form.surface.len() > MAX_SURFACES {
        return Err(bad(form.surface[MAX_SURFACES].span(), format!("more than {MAX_SURFACES} surfaces")));
    }
    let positive = |v: &Spanned<f64>, key: &str| -> Result<f64, PackageError> {
        let x = *v.get_ref();
        if x.is_finite() && x > 0.0 { Ok(x) } else { Err(bad(v.span(), format!("`{key}` = {x}: must be positive"))) }
    };
    let finite = |v: &Spanned<f64>, key: &str| -> Result<f64, PackageError> {
        let x = *v.get_ref();
        if x.is_finite() { Ok(x) } else { Err(bad(v.span(), format!("`{key}` = {x}: not a finite number"))) }
    };
    let mut out = Vec::with_capacity(form.surface.len());
    for sf in &form.surface {
        let w = sf.get_ref();
        let apex = *w.apex_m.get_ref();
        if !apex.iter().all(|x| x.is_finite()) {
            return Err(bad(w.apex_m.span(), "`apex_m`: not finite numbers".into()));
        }
        if w.partition.is_empty() {
            return Err(bad(sf.span(), "a surface needs at least one [[surface.partition]]".into()));
        }
        if w.partition.len() > MAX_SURFACES {
            return Err(bad(sf.span(), format!("more than {MAX_SURFACES} partitions")));
        }
        let mut partitions = Vec::with_capacity(w.partition.len());
        for pf in &w.partition {
            let p = pf.get_ref();
            let sweep = finite(&p.sweep_deg, "sweep_deg")?;
            if sweep.abs() >= 89.0 {
                return Err(bad(p.sweep_deg.span(), format!("`sweep_deg` = {sweep}: a sweep of 89 deg or more")));
            }
            let twist = *p.twist_deg.get_ref();
            if !twist.iter().all(|x| x.is_finite()) {
                return Err(bad(p.twist_deg.span(), "`twist_deg`: not finite numbers".into()));
            }
            let flap = match (&p.flap_chord_fraction, &p.flap) {
                (None, None) => None,
                (Some(fc), Some(kind)) => {
                    let f = *fc.get_ref();
                    if !(f > 0.0 && f < 1.0) {
                        return Err(bad(fc.span(), format!("`flap_chord_fraction` = {f}: must be between 0 and 1")));
                    }
                    Some(Flap { chord_fraction: f, symmetric: matches!(kind.get_ref(), FlapKind::Symmetric) })
                }
                _ => {
                    return Err(bad(
                        pf.span(),
                        "a flap needs both `flap_chord_fraction` and `flap` (\"symmetric\" or \"antisymmetric\")"
                            .into(),
                    ));
                }
            };
            partitions.push(Partition {
                span_m: positive(&p.span_m, "span_m")?,
                taper: positive(&p.taper, "taper")?,
                sweep_rad: sweep.to_radians(),
                dihedral_rad: finite(&p.dihedral_deg, "dihedral_deg")?.to_radians(),
                twist_rad: twist.map(f64::to_radians),
                airfoil: p.airfoil.clone(),
                flap,
            });
        }
        out.push(Surface {
            symmetric: w.symmetric,
            apex_m: apex,
            root_chord_m: positive(&w.root_chord_m, "root_chord_m")?,
            partitions,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wing() -> Surface {
        Surface {
            symmetric: true,
            apex_m: [0.1, 0.0, 0.02],
            root_chord_m: 0.38,
            partitions: vec![
                Partition {
                    span_m: 0.55,
                    taper: 1.0,
                    sweep_rad: 0.0,
                    dihedral_rad: 0.0,
                    twist_rad: [0.0, -0.01],
                    airfoil: ["4412".into(), "4412".into()],
                    flap: None,
                },
                Partition {
                    span_m: 0.5,
                    taper: 0.75,
                    sweep_rad: 0.1,
                    dihedral_rad: 3f64.to_radians(),
                    twist_rad: [-0.01, -0.03],
                    airfoil: ["4412".into(), "0012".into()],
                    flap: Some(Flap { chord_fraction: 0.25, symmetric: false }),
                },
            ],
        }
    }

    #[test]
    fn written_surfaces_read_back() {
        let text = surfaces_toml("test", &[wing()]);
        let back = parse(Path::new("surfaces.toml"), &text).unwrap();
        assert_eq!(back.len(), 1);
        let (a, b) = (&wing(), &back[0]);
        assert_eq!((a.symmetric, a.apex_m, a.root_chord_m), (b.symmetric, b.apex_m, b.root_chord_m));
        for (p, q) in a.partitions.iter().zip(&b.partitions) {
            assert_eq!((p.span_m, p.taper, &p.airfoil, &p.flap), (q.span_m, q.taper, &q.airfoil, &q.flap));
            // through degrees and back
            for (x, y) in
                [(p.sweep_rad, q.sweep_rad), (p.dihedral_rad, q.dihedral_rad), (p.twist_rad[1], q.twist_rad[1])]
            {
                assert!((x - y).abs() < 1e-15, "{x} {y}");
            }
        }
    }

    #[test]
    fn bad_surfaces_name_the_key_and_its_line() {
        let good = surfaces_toml("test", &[wing()]);
        let line_of = |text: &str, key: &str| text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        for (from, to, key, want) in [
            ("root_chord_m = 0.38", "root_chord_m = 0.0", "root_chord_m", "must be positive"),
            ("span_m = 0.5\n", "span_m = nan\n", "span_m = nan", "must be positive"),
            ("taper = 0.75", "taper = -0.75", "taper = -0.75", "must be positive"),
            ("sweep_deg = 5.7", "sweep_deg = 89.5", "sweep_deg = 89.5", "89 deg or more"),
            ("flap_chord_fraction = 0.25", "flap_chord_fraction = 1.25", "flap_chord_fraction", "between 0 and 1"),
            ("taper = 1.0", "tapper = 1.0", "tapper", "unknown field `tapper`"),
        ] {
            assert!(good.contains(from), "{from} in\n{good}");
            let bad = good.replacen(from, to, 1);
            let e = parse(Path::new("surfaces.toml"), &bad).unwrap_err();
            let PackageError::Toml { line_col: Some((line, _)), message, .. } = &e else { panic!("{e:?}") };
            assert_eq!(*line, line_of(&bad, key), "{to}: {e}");
            assert!(message.contains(want), "{to}: {message}");
        }
        // a flap half given
        let bad = good.replacen("flap = \"antisymmetric\"\n", "", 1);
        assert!(format!("{:?}", parse(Path::new("s"), &bad).unwrap_err()).contains("needs both"));
    }
}
