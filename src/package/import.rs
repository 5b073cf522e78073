//! Tornado's sweep files to a package on disk: the import, the airframe it edits, the files
//! written, and the package read back and checked. What `x2c import` does; `x2c new --tornado`
//! builds on it.

use super::derive::{DeriveError, DeriveOptions, Design, Drive, PROPELLER_TABLE, derive};
use super::draft::{DraftOptions, PackageFiles, airframe_files, from_draft};
use super::write::{Target, write_package};
use super::{AIRCRAFT_TOML, Diagnostic, Package, PackageError, validate};
use crate::io::write::WriteError;
use std::path::{Path, PathBuf};
use vocab::Derivative;

/// How to import.
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    /// The package directory to write (default: `aircraft/<JID>`).
    pub out: Option<PathBuf>,
    /// A file (an aircraft.toml) whose airframe sections the package takes.
    pub airframe: Option<PathBuf>,
    /// CD0 to write, over the airframe's.
    pub cd0: Option<f64>,
    /// Terms taken from Tornado's derivative columns instead of the sweeps.
    pub use_columns: Vec<Derivative>,
    /// Replace a package that is there.
    pub force: bool,
}

/// Where the package's airframe sections came from.
#[derive(Debug, Clone, PartialEq)]
pub enum Airframe {
    /// The `--airframe` file.
    Given(PathBuf),
    /// The package being replaced, or the scaffold of `x2c new`: everything but the
    /// aerodynamic sections is kept.
    Kept(PathBuf),
    /// None: the package has no `[mass]`, `[propulsion]`, `[controls]` or `[initial]` yet.
    Missing,
}

/// What an import did.
#[derive(Debug)]
pub struct Imported {
    /// The package directory written.
    pub out: PathBuf,
    /// Tornado's non-fatal findings, one sentence each.
    pub warnings: Vec<String>,
    /// Where the airframe came from.
    pub airframe: Airframe,
    /// Whether CD0 was given (`--cd0` or the airframe's `[drag] cd0`); without it only
    /// Tornado's induced drag is modelled.
    pub has_cd0: bool,
    /// Tornado's moment reference point (`geo.ref_point`, m: aft, right, up of the geometry
    /// origin), where the c.g. is taken.
    pub moment_reference_m: Option<[f64; 3]>,
    /// The files written, relative to `out`.
    pub written: Vec<PathBuf>,
    /// The package read back.
    pub package: Package,
    /// What checking it found.
    pub diagnostics: Vec<Diagnostic>,
}

/// Why an import failed.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// Tornado's files could not be read.
    #[error(transparent)]
    Tornado(#[from] tornado::ImportError),
    /// The target holds a package and `force` was not given.
    #[error("{0}")]
    Refused(String),
    /// The airframe file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The airframe, or the package written, is not valid.
    #[error(transparent)]
    Package(#[from] PackageError),
    /// The package could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The airframe cannot be derived from the set.
    #[error(transparent)]
    Derive(#[from] DeriveError),
}

/// The package directory an import of job `jid` writes.
pub fn target(jid: &str, opts: &ImportOptions) -> PathBuf {
    opts.out.clone().unwrap_or_else(|| PathBuf::from("aircraft").join(jid))
}

/// Imports `discovery` (found by [`tornado::discover`]) as `opts` say, calling `progress`
/// before each file is read.
pub fn import(
    discovery: &tornado::Discovery,
    opts: &ImportOptions,
    progress: impl FnMut(&Path),
) -> Result<Imported, ImportError> {
    let out = target(&discovery.jid, opts);
    // a directory from `x2c new` (no tables yet) is filled in; a package is replaced only with force
    if let Some(why) = Target::of(&out).refusal(&out, opts.force) {
        return Err(ImportError::Refused(why));
    }
    let draft = tornado::import(discovery, &mat5::Limits::default(), progress)?;
    let existing = out.join(AIRCRAFT_TOML);
    let airframe = match (&opts.airframe, existing.exists()) {
        (Some(f), _) => Airframe::Given(f.clone()),
        (None, true) => Airframe::Kept(existing),
        (None, false) => Airframe::Missing,
    };
    let base_path = match &airframe {
        Airframe::Given(p) | Airframe::Kept(p) => Some(p.as_path()),
        Airframe::Missing => None,
    };
    let base_text = match base_path {
        Some(p) => Some(std::fs::read_to_string(p).map_err(|source| ImportError::Read { path: p.into(), source })?),
        None => None,
    };
    let has_cd0 = opts.cd0.is_some()
        || base_text
            .as_deref()
            .and_then(|t| t.parse::<toml_edit::DocumentMut>().ok())
            .is_some_and(|d| d.get("drag").and_then(|t| t.get("cd0")).is_some());
    let draft_opts = DraftOptions {
        cd0: opts.cd0,
        use_columns: opts.use_columns.clone(),
        tool: format!("x2c {}", env!("CARGO_PKG_VERSION")),
    };
    let mut files = from_draft(&draft, base_path.zip(base_text.as_deref()), &draft_opts)?;
    // an airframe from elsewhere brings the files it names (a propeller table, say)
    let elsewhere = base_path.filter(|p| p.parent() != Some(out.as_path()));
    if let Some((path, text)) = elsewhere.zip(base_text.as_deref()) {
        files.files.extend(airframe_files(path, text)?);
    }
    let scaffold = out.join(AIRCRAFT_TOML).exists() && !out.join("tables").exists();
    write_package(&out, &files, opts.force || scaffold)?;
    let package = Package::load(&out)?;
    let diagnostics = validate(&package);
    Ok(Imported {
        out,
        warnings: draft.warnings,
        airframe,
        has_cd0,
        moment_reference_m: draft.moment_reference_m,
        written: files.files.into_iter().map(|(rel, _)| rel).collect(),
        package,
        diagnostics,
    })
}

/// What `x2c new NAME --tornado DIR` made: the package and the design it derived.
#[derive(Debug)]
pub struct Created {
    /// The import of the set into it.
    pub imported: Imported,
    /// What was derived, with the figures of its rules.
    pub design: Design,
}

/// The manoeuvres a derived package gets, stated relative to the design
/// (docs/package.md, "Relative to the design"): (file, text).
pub const RELATIVE_MANEUVERS: [(&str, &str); 6] = [
    ("maneuvers/takeoff.toml", include_str!("templates/maneuvers/takeoff.toml")),
    ("maneuvers/landing.toml", include_str!("templates/maneuvers/landing.toml")),
    ("maneuvers/stall.toml", include_str!("templates/maneuvers/stall.toml")),
    ("maneuvers/circuit.toml", include_str!("templates/maneuvers/circuit.toml")),
    ("maneuvers/pitch-doublet.toml", include_str!("templates/maneuvers/pitch-doublet.toml")),
    ("maneuvers/roll-doublet.toml", include_str!("templates/maneuvers/roll-doublet.toml")),
];

/// The files of the embedded package a derived package gets as they are.
pub const SHIPPED: [&str; 2] = ["maneuvers/uncommanded.toml", "maneuvers/gust.toml"];

/// Makes the package `name` at `opts.out` from the Tornado set `discovery`: the import, and
/// an airframe derived from its geometry and `derive_opts` (see [`super::derive`]), with a
/// `geometry.toml`, the propeller's table and the shipped manoeuvres. Nothing is written when
/// the set cannot give a design; a directory that exists is replaced only with `opts.force`.
pub fn create(
    discovery: &tornado::Discovery,
    name: &str,
    opts: &ImportOptions,
    derive_opts: &DeriveOptions,
    progress: impl FnMut(&Path),
) -> Result<Created, ImportError> {
    let out = target(name, opts);
    if out.exists() && !opts.force {
        return Err(ImportError::Refused(format!("{} exists; pass --force to replace it", out.display())));
    }
    let draft = tornado::import(discovery, &mat5::Limits::default(), progress)?;
    let table = super::embedded_file(PROPELLER_TABLE).unwrap_or_default();
    let design = derive(name, &draft, derive_opts, table)?;
    let airframe = design.aircraft_toml();
    let base = out.join(AIRCRAFT_TOML);
    let draft_opts = DraftOptions {
        cd0: opts.cd0,
        use_columns: opts.use_columns.clone(),
        tool: format!("x2c {}", env!("CARGO_PKG_VERSION")),
    };
    let mut files: PackageFiles = from_draft(&draft, Some((base.as_path(), airframe.as_str())), &draft_opts)?;
    files.files.push((PathBuf::from("geometry.toml"), design.geometry_toml.clone()));
    if derive_opts.drive != Drive::Thrust {
        files.files.push((PathBuf::from("propeller.csv"), table.to_string()));
    }
    for (rel, text) in RELATIVE_MANEUVERS {
        files.files.push((PathBuf::from(rel), text.to_string()));
    }
    for rel in SHIPPED {
        if let Some(text) = super::embedded_file(rel) {
            files.files.push((PathBuf::from(rel), text.to_string()));
        }
    }
    write_package(&out, &files, opts.force)?;
    let package = Package::load(&out)?;
    let diagnostics = validate(&package);
    let imported = Imported {
        out,
        warnings: draft.warnings,
        airframe: Airframe::Given(base),
        has_cd0: true,
        moment_reference_m: draft.moment_reference_m,
        written: files.files.into_iter().map(|(rel, _)| rel).collect(),
        package,
        diagnostics,
    };
    Ok(Created { imported, design })
}
