//! Tornado axes to standard body axes: the only module that knows Tornado's sign conventions.
//!
//! Tornado's geometry axes are x aft, y starboard, z up (`CONVENTIONS.txt` C.1). Standard body
//! axes are x forward, y starboard, z down. The one is the other rotated 180 degrees about y:
//! `x_b = -x_T, y_b = y_T, z_b = -z_T`. Hence (derivation in `docs/conventions.md`):
//!
//! * a moment about x or z changes sign (`Cl_b = -Cl_T`, `Cn_b = -Cn_T`), one about y does not;
//! * CL, CD (wind axes, defined by the flow), CY (body y) and Cm keep their signs;
//! * the rates about x and z change sign (`p = -P`, `r = -R`), `q = +Q`; alpha and beta keep
//!   their meaning (C.1);
//! * controls: `delta_e = +delta` (TE down), `delta_a = +delta` (right TE down); for a fin built
//!   with dihedral +90 degrees Tornado's `+delta` moves the TE to starboard, and the standard
//!   `+delta_r` is TE to port, so `delta_r = -delta` (`+delta` for a ventral fin, dihedral -90).

use crate::error::{ImportError, ImportErrorKind};
use crate::kind::SweepKind;
use crate::sweep::SweepFile;
use crate::{ColumnDerivative, TableGroup, TableKind};
use vocab::{Coefficient, Variable};

/// The row of `results.matrix` (0-based) that holds a coefficient: CL CD CC Cl Cm Cn CX CY CZ.
/// CY is row 8, the body side force; row 3 (CC) is the wind-axis crosswind force the thesis used.
fn tornado_row(c: Coefficient) -> usize {
    match c {
        Coefficient::CL => 0,
        Coefficient::CD => 1,
        Coefficient::Cl => 3,
        Coefficient::Cm => 4,
        Coefficient::Cn => 5,
        Coefficient::CY => 7,
    }
}

/// Tornado-to-body sign of a coefficient: moments about x and z reverse.
fn sign(c: Coefficient) -> f64 {
    match c {
        Coefficient::Cl | Coefficient::Cn => -1.0,
        _ => 1.0,
    }
}

/// The coefficients tabulated from each sweep.
fn coefficients(kind: SweepKind) -> &'static [Coefficient] {
    use Coefficient::*;
    match kind {
        SweepKind::Alpha | SweepKind::Elevator => &[CL, CD, Cm],
        SweepKind::Q => &[CL, Cm],
        _ => &[CY, Cl, Cn],
    }
}

/// The Tornado derivative column (0-based) that differentiates by this sweep's variable.
fn derivative_column(kind: SweepKind) -> Option<usize> {
    match kind {
        SweepKind::Alpha => Some(1),
        SweepKind::Beta => Some(2),
        SweepKind::P => Some(3),
        SweepKind::Q => Some(4),
        SweepKind::R => Some(5),
        _ => None,
    }
}

/// Tornado-to-body factor for the abscissa of `kind`: the sign, times `b/2V` or `c/2V` for rates.
fn abscissa_factor(s: &SweepFile, warnings: &mut Vec<String>) -> f64 {
    let b2v = s.reference.span_m / (2.0 * s.condition.airspeed_mps);
    let c2v = s.reference.chord_m / (2.0 * s.condition.airspeed_mps);
    match s.kind {
        SweepKind::Alpha | SweepKind::Beta | SweepKind::Aileron | SweepKind::Elevator => 1.0,
        SweepKind::P | SweepKind::R => -b2v,
        SweepKind::Q => c2v,
        SweepKind::Rudder | SweepKind::RudderLeft | SweepKind::RudderRight => fin_sign(s, warnings),
    }
}

/// `delta_r / delta`: -1 for fins built upward (dihedral +90), +1 for ventral fins.
fn fin_sign(s: &SweepFile, warnings: &mut Vec<String>) -> f64 {
    let up = s.fin_dihedrals_rad.iter().filter(|d| d.sin() > 0.0).count();
    let down = s.fin_dihedrals_rad.len() - up;
    match (up, down) {
        (0, 0) => {
            warnings.push(format!(
                "{}: no flapped vertical surface in `geo`; assuming the rudder is an upward fin (delta_r = -delta)",
                s.path.display()
            ));
            -1.0
        }
        (_, 0) => -1.0,
        (0, _) => 1.0,
        _ => {
            warnings.push(format!(
                "{}: the geometry has both upward and ventral flapped fins; assuming the swept rudder is an upward fin (delta_r = -delta)",
                s.path.display()
            ));
            -1.0
        }
    }
}

/// Index of the zero point of increasing `xs`, within a tolerance for Tornado's `a:b:c` sweeps
/// (whose "0" can be 1e-16).
fn zero_index(xs: &[f64]) -> Option<usize> {
    let scale = xs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let tol = (1e-9 * scale).max(1e-300);
    xs.iter().position(|x| x.abs() <= tol)
}

/// Linear interpolation of `ys(xs)` at 0, when 0 lies inside `xs`.
fn value_at_zero(xs: &[f64], ys: &[f64]) -> Option<f64> {
    let i = xs.windows(2).position(|w| matches!(w, [a, b] if *a <= 0.0 && 0.0 <= *b))?;
    let (x0, x1, y0, y1) = (*xs.get(i)?, *xs.get(i + 1)?, *ys.get(i)?, *ys.get(i + 1)?);
    Some(y0 + (y1 - y0) * (0.0 - x0) / (x1 - x0))
}

/// Converts one sweep to a body-axis table group.
pub(crate) fn convert_sweep(s: &SweepFile, warnings: &mut Vec<String>) -> Result<TableGroup, ImportError> {
    let factor = abscissa_factor(s, warnings);
    let mut order: Vec<usize> = (0..s.sweep.len()).collect();
    if factor < 0.0 {
        order.reverse();
    }
    let breakpoints: Vec<f64> = order.iter().filter_map(|&k| s.sweep.get(k).map(|x| x * factor)).collect();
    let kind = if s.kind == SweepKind::Alpha { TableKind::Absolute } else { TableKind::Increment };
    let zero = zero_index(&breakpoints);
    if kind == TableKind::Increment && zero.is_none() {
        let (min, max) = (breakpoints.first().copied().unwrap_or(0.0), breakpoints.last().copied().unwrap_or(0.0));
        if !(min < 0.0 && 0.0 < max) {
            return Err(ImportError::at(
                &s.path,
                ImportErrorKind::NoZeroPoint { field: format!("results.{}", s.kind.sweep_field()), min, max },
            ));
        }
        warnings.push(format!("{}: the sweep has no point at 0; the increment base is interpolated", s.path.display()));
    }
    let mut columns = Vec::new();
    for &c in coefficients(s.kind) {
        let mut ys: Vec<f64> = order
            .iter()
            .filter_map(|&k| s.pages.get(k))
            .map(|p| sign(c) * p.get(tornado_row(c)).map_or(f64::NAN, |r| r[0]))
            .collect();
        if kind == TableKind::Increment {
            let base = match zero {
                Some(i) => ys.get(i).copied(),
                None => value_at_zero(&breakpoints, &ys),
            }
            .unwrap_or(0.0);
            for y in &mut ys {
                *y -= base;
            }
            if let Some(i) = zero {
                if let Some(y) = ys.get_mut(i) {
                    *y = 0.0;
                }
            }
        }
        columns.push((c, ys));
    }
    let mut breakpoints = breakpoints;
    if let Some(i) = zero {
        if let Some(x) = breakpoints.get_mut(i) {
            *x = 0.0;
        }
    }
    Ok(TableGroup { variable: s.kind.variable(), kind, breakpoints, columns, sources: vec![s.path.clone()] })
}

/// Sums the groups of one variable (the two halves of a twin rudder) into one.
pub(crate) fn sum_groups(groups: Vec<TableGroup>) -> Result<TableGroup, ImportError> {
    let mut it = groups.into_iter();
    let Some(mut first) = it.next() else {
        return Err(ImportError::dir(ImportErrorKind::NoSweeps));
    };
    for g in it {
        let same = g.breakpoints.len() == first.breakpoints.len()
            && g.breakpoints
                .iter()
                .zip(&first.breakpoints)
                .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0));
        if !same {
            let file = g.sources.first().cloned().unwrap_or_default();
            return Err(ImportError::at(&file, ImportErrorKind::RudderBreakpoints));
        }
        for ((_, acc), (_, add)) in first.columns.iter_mut().zip(&g.columns) {
            for (a, b) in acc.iter_mut().zip(add) {
                *a += b;
            }
        }
        first.sources.extend(g.sources);
    }
    Ok(first)
}

/// Tornado's own derivative columns at the sweep's zero point, in body axes.
pub(crate) fn columns(s: &SweepFile) -> Result<Vec<ColumnDerivative>, ImportError> {
    let Some(col) = derivative_column(s.kind) else {
        return Ok(Vec::new());
    };
    let Some(k) = zero_index(&s.sweep) else {
        return Ok(Vec::new());
    };
    let Some(page) = s.pages.get(k) else {
        return Ok(Vec::new());
    };
    let variable = s.kind.variable();
    // d(C_b)/d(x_b) = sign(C) * sign(x) * d(C_T)/d(x_T); only p and r reverse among the variables.
    let var_sign = match variable {
        Variable::PHat | Variable::RHat => -1.0,
        _ => 1.0,
    };
    Ok(coefficients(s.kind)
        .iter()
        .filter_map(|&c| {
            let v = page.get(tornado_row(c))?.get(col)?;
            Some(ColumnDerivative { coefficient: c, variable, value: sign(c) * var_sign * v, source: s.path.clone() })
        })
        .collect())
}

/// Tornado's wings in body axes from the moment reference point `reference_m` (Tornado's axes;
/// the geometry origin without one): x forward, y starboard, z down. The angles keep their
/// senses (sweep positive tip aft, dihedral positive tip up, twist positive nose up).
pub(crate) fn surfaces(wings: &[crate::TornadoWing], reference_m: Option<[f64; 3]>) -> Vec<crate::Surface> {
    let r = reference_m.unwrap_or([0.0; 3]);
    wings
        .iter()
        .map(|w| crate::Surface {
            symmetric: w.symmetric,
            // + 0.0: no negative zeros in the package
            apex_m: [-(w.apex_m[0] - r[0]) + 0.0, w.apex_m[1] - r[1] + 0.0, -(w.apex_m[2] - r[2]) + 0.0],
            root_chord_m: w.root_chord_m,
            partitions: w.partitions.clone(),
        })
        .collect()
}
