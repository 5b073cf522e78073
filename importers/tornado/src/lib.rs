//! Reads the `.mat` files that Tornado (the vortex-lattice program) writes for its parameter
//! sweeps, and converts them to standard body axes: an aircraft-package *draft*.
//!
//! Pipeline: [`discover`] finds the sweep files of one job (JID) in a directory by Tornado's
//! naming convention; [`read_sweep`] reads and validates one file; [`build_draft`] checks that the
//! files agree on reference geometry and flight condition, converts signs and abscissae to body
//! axes (the `convert` module, the only place that knows Tornado's axes), forms increments and
//! nondimensional rates, and keeps Tornado's own derivative columns for comparison.
//!
//! This crate knows nothing of the simulation engine or of the package file format: the draft
//! is plain data, and the `x2c` crate turns it into a package.

mod convert;
mod discover;
mod error;
mod geometry;
mod kind;
mod sweep;

pub use discover::{Discovery, IgnoredFile, discover};
pub use error::{ImportError, ImportErrorKind};
pub use geometry::{GeoError, TornadoWing, read_geometry, wing_area_m2};
pub use kind::SweepKind;
pub use sweep::{Condition, SweepFile, read_sweep};
pub use vocab::{Coefficient, Reference, Variable};

use std::path::PathBuf;

/// How a table enters the coefficient sum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableKind {
    /// The full coefficient at the base state (the alpha sweep).
    Absolute,
    /// The change from the sweep's zero point.
    Increment,
}

/// One sweep, converted: breakpoints of one variable and one column per coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct TableGroup {
    /// The independent variable, in body axes.
    pub variable: Variable,
    /// Absolute or increment.
    pub kind: TableKind,
    /// Breakpoints, strictly increasing: radians for angles, nondimensional for rates.
    pub breakpoints: Vec<f64>,
    /// One column per coefficient, same length as `breakpoints`, standard body-axis signs.
    pub columns: Vec<(Coefficient, Vec<f64>)>,
    /// The files the group came from (two for a twin rudder).
    pub sources: Vec<PathBuf>,
}

/// A derivative from Tornado's own derivative columns (`results.matrix(row, 2..6, k)`), in body
/// axes, at the sweep's zero point.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnDerivative {
    /// The coefficient differentiated.
    pub coefficient: Coefficient,
    /// The variable (per radian for angles, per unit of nondimensional rate).
    pub variable: Variable,
    /// The value.
    pub value: f64,
    /// The file it came from.
    pub source: PathBuf,
}

/// A trailing-edge flap over its partition's whole span.
#[derive(Debug, Clone, PartialEq)]
pub struct Flap {
    /// Its chord as a fraction of the local chord, from the trailing edge.
    pub chord_fraction: f64,
    /// Deflected alike on the mirrored half (a flap, an elevator), or opposite (an aileron).
    pub symmetric: bool,
}

/// One partition of a lifting surface: a straight-tapered panel from its root chord to its tip
/// chord, both streamwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Partition {
    /// Span along the dihedral \[m\] (the tip is `span cos(dihedral)` outboard).
    pub span_m: f64,
    /// Tip chord over root chord.
    pub taper: f64,
    /// Quarter-chord sweep, positive with the tip aft \[rad\].
    pub sweep_rad: f64,
    /// Dihedral, positive with the tip up \[rad\].
    pub dihedral_rad: f64,
    /// Twist at the root and the tip about the local quarter chord, positive nose up \[rad\].
    pub twist_rad: [f64; 2],
    /// The airfoils at the root and the tip (a NACA four-digit designation, `0` for a flat plate).
    pub airfoil: [String; 2],
    /// Its flap.
    pub flap: Option<Flap>,
}

/// A lifting surface (Tornado's "wing": a wing, a tail, a fin).
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// Mirrored in the plane of symmetry.
    pub symmetric: bool,
    /// The root chord's leading edge, body axes from the moment reference point \[m\].
    pub apex_m: [f64; 3],
    /// The root chord \[m\].
    pub root_chord_m: f64,
    /// Root to tip.
    pub partitions: Vec<Partition>,
}

impl Surface {
    /// The leading and trailing edges of its chord at the root and at each partition's tip, in
    /// body axes from the moment reference point \[m\], untwisted: the right half of a mirrored
    /// surface, or the whole of one that is not. A partition's tip leading edge lies `span
    /// cos(dihedral)` outboard and `span sin(dihedral)` up of its root's, its quarter chord swept
    /// aft by the sweep; the next partition starts there.
    pub fn chord_stations_m(&self) -> Vec<[[f64; 3]; 2]> {
        // Tornado's axes about the apex (x aft, y starboard, z up), then body axes
        let body = |t: [f64; 3]| [self.apex_m[0] - t[0], self.apex_m[1] + t[1], self.apex_m[2] - t[2]];
        let (mut le, mut c) = ([0.0_f64; 3], self.root_chord_m);
        let mut out = vec![[body(le), body([c, 0.0, 0.0])]];
        for p in &self.partitions {
            let ct = c * p.taper;
            // the portable libm, so that a derived airframe is the same on any machine
            let (sg, cg) = (libm::sin(p.dihedral_rad), libm::cos(p.dihedral_rad));
            let dx = 0.25 * c + p.span_m * libm::tan(p.sweep_rad) - 0.25 * ct;
            le = [le[0] + dx, le[1] + p.span_m * cg, le[2] + p.span_m * sg];
            c = ct;
            out.push([body(le), body([le[0] + c, le[1], le[2]])]);
        }
        out
    }
}

/// Everything the importer learned, in body axes and SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Draft {
    /// The job identity tag.
    pub jid: String,
    /// `geo.name` of the alpha file.
    pub geometry_name: String,
    /// The reference geometry common to all files.
    pub reference: Reference,
    /// The flight condition common to all files.
    pub condition: Condition,
    /// The point Tornado took the moments about (`geo.ref_point` of the alpha file), in
    /// Tornado's geometry axes: x aft, y starboard, z up, from the geometry origin \[m\]. The
    /// package's c.g. is this point unless `[mass] cg_offset` moves it.
    pub moment_reference_m: Option<[f64; 3]>,
    /// The centre the rate sweeps rotated about (`geo.CG`), same axes \[m\].
    pub rotation_centre_m: Option<[f64; 3]>,
    /// The lifting surfaces (the alpha file's `geo`) in body axes, from the moment reference
    /// point; empty when the file has no usable `geo` (a warning says why).
    pub surfaces: Vec<Surface>,
    /// The converted tables, in a fixed order (alpha, beta, controls, rates).
    pub groups: Vec<TableGroup>,
    /// Tornado's own derivative columns.
    pub columns: Vec<ColumnDerivative>,
    /// Variables whose sweep was missing: their terms are zero.
    pub absent: Vec<Variable>,
    /// Non-fatal findings, one sentence each.
    pub warnings: Vec<String>,
    /// The files read.
    pub files: Vec<PathBuf>,
}

/// Reads every sweep file of `discovery` (calling `progress` before each) and builds the draft.
pub fn import(
    discovery: &Discovery,
    limits: &mat5::Limits,
    mut progress: impl FnMut(&std::path::Path),
) -> Result<Draft, ImportError> {
    let mut sweeps = Vec::with_capacity(discovery.sweeps.len());
    for (kind, path) in &discovery.sweeps {
        progress(path);
        sweeps.push(read_sweep(path, *kind, limits)?);
    }
    build_draft(&discovery.jid, &sweeps, discovery.warnings.clone())
}

/// Builds the draft from sweeps already read (one per kind; the alpha sweep is required).
pub fn build_draft(jid: &str, sweeps: &[SweepFile], mut warnings: Vec<String>) -> Result<Draft, ImportError> {
    let alpha = sweeps
        .iter()
        .find(|s| s.kind == SweepKind::Alpha)
        .ok_or_else(|| ImportError::dir(ImportErrorKind::NoAlphaSweep { jid: jid.into() }))?;
    sweep::check_consistency(alpha, sweeps)?;
    let reference = alpha.reference;
    let condition = alpha.condition;
    let mut groups = Vec::new();
    let mut columns = Vec::new();
    for &variable in Variable::SWEPT {
        let of_var: Vec<&SweepFile> = sweeps.iter().filter(|s| s.kind.variable() == variable).collect();
        if of_var.is_empty() {
            continue;
        }
        let mut converted = Vec::with_capacity(of_var.len());
        for s in &of_var {
            converted.push(convert::convert_sweep(s, &mut warnings)?);
        }
        let group = convert::sum_groups(converted)?;
        groups.push(group);
        // control sweeps have no derivative columns, so a twin rudder adds none twice
        for s in &of_var {
            columns.extend(convert::columns(s)?);
        }
    }
    if let (Some(a), Some(b)) = (alpha.ref_point_m, alpha.rotation_centre_m) {
        if a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-6) {
            warnings.push(format!(
                "geo.ref_point ({:.4}, {:.4}, {:.4}) m and geo.CG ({:.4}, {:.4}, {:.4}) m differ: the moments are about the first, the rate sweeps rotate about the second; x2c takes the c.g. at geo.ref_point",
                a[0], a[1], a[2], b[0], b[1], b[2]
            ));
        }
    }
    let surfaces = match &alpha.geometry {
        None => {
            warnings.push("no geo in the alpha sweep: the package gets no lifting geometry (no 3-D model)".into());
            Vec::new()
        }
        Some(Err(e)) => {
            warnings
                .push(format!("{}: {e}: the package gets no lifting geometry (no 3-D model)", alpha.path.display()));
            Vec::new()
        }
        Some(Ok(wings)) => convert::surfaces(wings, alpha.ref_point_m),
    };
    let absent: Vec<Variable> =
        Variable::SWEPT.iter().copied().filter(|v| !groups.iter().any(|g| g.variable == *v)).collect();
    for v in &absent {
        warnings.push(format!("no {} sweep: its terms are zero and the package records them as absent", v.name()));
    }
    Ok(Draft {
        jid: jid.to_string(),
        geometry_name: alpha.geometry_name.clone(),
        reference,
        condition,
        moment_reference_m: alpha.ref_point_m,
        rotation_centre_m: alpha.rotation_centre_m,
        surfaces,
        groups,
        columns,
        absent,
        warnings,
        files: sweeps.iter().map(|s| s.path.clone()).collect(),
    })
}
