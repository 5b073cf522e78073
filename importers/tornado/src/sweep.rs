//! Reading and validating one sweep file, still in Tornado's axes and units.

use crate::error::{ImportError, ImportErrorKind};
use crate::kind::SweepKind;
use mat5::{Array, MatFile};
use std::path::{Path, PathBuf};
use vocab::Reference;

/// Flight condition (`state` struct), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// `state.AS`, true airspeed \[m/s\].
    pub airspeed_mps: f64,
    /// `state.ALT`, altitude \[m\].
    pub altitude_m: f64,
    /// `state.rho`, air density \[kg/m^3\].
    pub density_kg_m3: f64,
    /// `state.alpha`, base angle of attack \[rad\].
    pub alpha_rad: f64,
}

/// One sweep file as Tornado wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFile {
    /// The file.
    pub path: PathBuf,
    /// Which sweep.
    pub kind: SweepKind,
    /// `geo.name`.
    pub geometry_name: String,
    /// The sweep vector in Tornado's units (rad, or rad/s for P, Q, R), strictly increasing.
    pub sweep: Vec<f64>,
    /// `results.matrix` as `pages\[k\]\[row\]\[col\]`: rows CL CD CC Cl Cm Cn CX CY CZ, columns value,
    /// d/dalpha, d/dbeta, d/dP*, d/dQ*, d/dR*; Tornado axes.
    pub pages: Vec<[[f64; 6]; 9]>,
    /// Reference geometry (`ref.S_ref`, `ref.b_ref`, `ref.C_mac`).
    pub reference: Reference,
    /// Flight condition.
    pub condition: Condition,
    /// Dihedral angles \[rad\] of the flapped partitions that are near-vertical fins.
    pub fin_dihedrals_rad: Vec<f64>,
    /// `geo.ref_point`, the point the moments are about, in Tornado's geometry axes (x aft,
    /// y starboard, z up, from the geometry origin) \[m\]; `None` without a usable `geo`.
    pub ref_point_m: Option<[f64; 3]>,
    /// `geo.CG`, the centre the rate sweeps rotate about, same axes \[m\].
    pub rotation_centre_m: Option<[f64; 3]>,
    /// The lifting surfaces of `geo`, or what is wrong with them; `None` without a `geo`.
    pub geometry: Option<Result<Vec<crate::geometry::TornadoWing>, crate::geometry::GeoError>>,
}

/// Reads and validates one sweep file.
pub fn read_sweep(path: &Path, kind: SweepKind, limits: &mat5::Limits) -> Result<SweepFile, ImportError> {
    let file = mat5::read_file(path, limits).map_err(|e| ImportError::at(path, ImportErrorKind::Mat(e)))?;
    from_mat(path, kind, &file)
}

/// Validates a parsed file as a sweep of `kind`.
pub fn from_mat(path: &Path, kind: SweepKind, file: &MatFile) -> Result<SweepFile, ImportError> {
    let err = |kind| ImportError::at(path, kind);
    let var = |name: &'static str| file.get(name).ok_or_else(|| err(ImportErrorKind::MissingVariable { name }));
    let results = var("results")?;
    let state = var("state")?;
    let reference = var("ref")?;
    let geo = file.get("geo");
    let field = |parent: &'static str, a: &'_ Array, name: &str| -> Result<Array, ImportError> {
        a.field(name).cloned().ok_or_else(|| err(ImportErrorKind::MissingField { field: format!("{parent}.{name}") }))
    };
    let scalar = |parent: &'static str, a: &Array, name: &str| -> Result<f64, ImportError> {
        let f = field(parent, a, name)?;
        let v = f.scalar_f64().ok_or_else(|| {
            err(ImportErrorKind::WrongClass {
                field: format!("{parent}.{name}"),
                expected: "a numeric scalar".into(),
                found: f.describe(),
            })
        })?;
        if !v.is_finite() {
            return Err(err(ImportErrorKind::NonFinite { field: format!("{parent}.{name}") }));
        }
        Ok(v)
    };
    let positive = |field: &'static str, v: f64| {
        if v > 0.0 { Ok(v) } else { Err(err(ImportErrorKind::NotPositive { field, value: v })) }
    };
    let reference = Reference {
        area_m2: positive("ref.S_ref", scalar("ref", reference, "S_ref")?)?,
        span_m: positive("ref.b_ref", scalar("ref", reference, "b_ref")?)?,
        chord_m: positive("ref.C_mac", scalar("ref", reference, "C_mac")?)?,
    };
    let condition = Condition {
        airspeed_mps: positive("state.AS", scalar("state", state, "AS")?)?,
        altitude_m: scalar("state", state, "ALT")?,
        density_kg_m3: positive("state.rho", scalar("state", state, "rho")?)?,
        alpha_rad: scalar("state", state, "alpha")?,
    };

    // results.matrix: double 9x6xN (9x6 when N = 1)
    let matrix = field("results", results, "matrix")?;
    let expected = "a double array 9x6xN";
    let wrong = |m: &Array| {
        err(ImportErrorKind::WrongClass {
            field: "results.matrix".into(),
            expected: expected.into(),
            found: m.describe(),
        })
    };
    let data = matrix.as_f64().ok_or_else(|| wrong(&matrix))?;
    let dims = &matrix.dims;
    let pages_n = match dims.as_slice() {
        [9, 6] => 1,
        [9, 6, n] => *n,
        _ => return Err(wrong(&matrix)),
    };

    let sweep_name = kind.sweep_field();
    let sweep_path = format!("results.{sweep_name}");
    let sweep_arr = field("results", results, sweep_name)?;
    let sweep = sweep_arr.numeric().map(|n| n.to_f64()).ok_or_else(|| {
        err(ImportErrorKind::WrongClass {
            field: sweep_path.clone(),
            expected: "a numeric vector".into(),
            found: sweep_arr.describe(),
        })
    })?;
    if sweep_arr.dims.iter().filter(|&&d| d != 1).count() > 1 {
        return Err(err(ImportErrorKind::WrongClass {
            field: sweep_path,
            expected: "a numeric vector".into(),
            found: sweep_arr.describe(),
        }));
    }
    if sweep.len() != pages_n {
        return Err(err(ImportErrorKind::LengthMismatch {
            sweep_field: sweep_path,
            sweep_len: sweep.len(),
            matrix_pages: pages_n,
        }));
    }
    if sweep.len() < 2 {
        return Err(err(ImportErrorKind::TooFewPoints { field: sweep_path, len: sweep.len() }));
    }
    for (i, x) in sweep.iter().enumerate() {
        if !x.is_finite() {
            return Err(err(ImportErrorKind::NonFinite { field: format!("{sweep_path}({})", i + 1) }));
        }
    }
    if let Some(i) = sweep.windows(2).position(|w| matches!(w, [a, b] if b <= a)) {
        return Err(err(ImportErrorKind::NotIncreasing { field: sweep_path, index: i + 2 }));
    }
    // column-major: element (r, c, k) is data[r + 9 c + 54 k]
    let mut pages = Vec::with_capacity(pages_n);
    for k in 0..pages_n {
        let mut page = [[0.0; 6]; 9];
        for (r, row) in page.iter_mut().enumerate() {
            for (c, cell) in row.iter_mut().enumerate() {
                let v = data.get(r + 9 * c + 54 * k).copied().unwrap_or(f64::NAN);
                if !v.is_finite() {
                    return Err(err(ImportErrorKind::NonFinite {
                        field: format!("results.matrix({},{},{})", r + 1, c + 1, k + 1),
                    }));
                }
                *cell = v;
            }
        }
        pages.push(page);
    }
    let geometry_name = geo.and_then(|g| g.field("name")).and_then(|n| n.as_string()).unwrap_or_default();
    Ok(SweepFile {
        path: path.to_path_buf(),
        kind,
        geometry_name,
        sweep,
        pages,
        reference,
        condition,
        fin_dihedrals_rad: geo.map(fin_dihedrals).unwrap_or_default(),
        ref_point_m: geo.and_then(|g| point(g, "ref_point")),
        rotation_centre_m: geo.and_then(|g| point(g, "CG")),
        geometry: geo.map(crate::geometry::read_geometry),
    })
}

/// A finite 3-vector field of `geo`.
fn point(geo: &Array, name: &str) -> Option<[f64; 3]> {
    match geo.field(name)?.as_f64()? {
        [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Some([*x, *y, *z]),
        _ => None,
    }
}

/// Dihedrals of flapped partitions that stand within 30 degrees of vertical (fins).
fn fin_dihedrals(geo: &Array) -> Vec<f64> {
    let (Some(flapped), Some(dihed)) =
        (geo.field("flapped").and_then(|a| a.as_f64()), geo.field("dihed").and_then(|a| a.as_f64()))
    else {
        return Vec::new();
    };
    flapped.iter().zip(dihed).filter(|(f, d)| **f != 0.0 && d.cos().abs() < 0.5).map(|(_, d)| *d).collect()
}

/// Checks that every file agrees with the alpha file on `ref` and `state` (relative 1e-9).
pub(crate) fn check_consistency(alpha: &SweepFile, all: &[SweepFile]) -> Result<(), ImportError> {
    for s in all {
        let pairs = [
            ("ref.S_ref", alpha.reference.area_m2, s.reference.area_m2),
            ("ref.b_ref", alpha.reference.span_m, s.reference.span_m),
            ("ref.C_mac", alpha.reference.chord_m, s.reference.chord_m),
            ("state.AS", alpha.condition.airspeed_mps, s.condition.airspeed_mps),
            ("state.ALT", alpha.condition.altitude_m, s.condition.altitude_m),
            ("state.rho", alpha.condition.density_kg_m3, s.condition.density_kg_m3),
        ];
        for (field, a, b) in pairs {
            if (a - b).abs() > 1e-9 * a.abs().max(b.abs()).max(1e-12) {
                return Err(ImportError::at(
                    &s.path,
                    ImportErrorKind::Inconsistent {
                        field,
                        reference_file: alpha.path.clone(),
                        reference_value: a,
                        value: b,
                    },
                ));
            }
        }
    }
    Ok(())
}
