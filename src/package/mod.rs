//! Aircraft packages: a directory with `aircraft.toml` and CSV tables.
//!
//! [`Package::load`] reads and parses (TOML syntax and schema errors carry line and column);
//! [`Package::aircraft`] converts units once and validates, giving the engine's
//! [`Aircraft`](crate::sim::models::aircraft::Aircraft); [`validate()`] adds the physical sanity checks of
//! `x2c check`. [`draft`] turns an importer draft into a package, and [`mod@write`] writes one
//! atomically, never replacing an existing package without `force`.

pub mod derive;
pub mod draft;
pub mod edit;
mod findings;
pub mod import;
mod load;
mod propulsion;
pub mod review;
pub mod schema;
mod stall;
pub mod surfaces;
pub mod tables;
pub mod validate;
pub mod write;

use crate::io::read::csv::{Csv, CsvError};
use crate::io::read::maneuver::{self, ManeuverFile};
use crate::sim::models::propeller::PropellerTable;
use crate::units;
pub use load::gyration_inertia;
use schema::{AircraftFile, FORMAT_VERSION};
use std::fmt;
use std::path::{Path, PathBuf};
use tables::CsvTable;
pub use validate::{Diagnostic, Severity, validate};

/// The package's main file name.
pub const AIRCRAFT_TOML: &str = "aircraft.toml";

/// The directory label of the embedded default package.
pub const EMBEDDED_LABEL: &str = "<embedded>/aircraft/x2c";

static EMBEDDED: include_dir::Dir<'_> = include_dir::include_dir!("$CARGO_MANIFEST_DIR/aircraft/x2c");

fn read_embedded(p: &Path) -> std::io::Result<String> {
    let rel = p.strip_prefix(EMBEDDED_LABEL).unwrap_or(p);
    EMBEDDED.get_file(rel).and_then(|f| f.contents_utf8()).map(str::to_string).ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::NotFound, format!("{} is not in the embedded package", rel.display()))
    })
}

/// Names of the manoeuvres shipped with the embedded package.
pub fn embedded_maneuvers() -> Vec<String> {
    EMBEDDED
        .get_dir("maneuvers")
        .map(|d| d.files().filter_map(|f| f.path().file_stem().map(|s| s.to_string_lossy().into_owned())).collect())
        .unwrap_or_default()
}

/// The text of a file of the embedded default package (`maneuvers/elevator-doublet.toml`).
pub fn embedded_file(rel: &str) -> Option<&'static str> {
    EMBEDDED.get_file(rel).and_then(|f| f.contents_utf8())
}

/// A package that could not be read at all (bad input).
#[derive(Debug)]
pub enum PackageError {
    /// A file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// `aircraft.toml` is not valid TOML or does not match the schema.
    Toml {
        /// The file.
        path: PathBuf,
        /// 1-based line and column, when known.
        line_col: Option<(usize, usize)>,
        /// The parser's message.
        message: String,
    },
    /// `geometry.toml` (the bodies of the 3-D model, and `x2c cd0`'s input) is bad.
    Geometry(crate::drag::geometry::GeometryError),
    /// A table file could not be parsed.
    Table {
        /// The file.
        path: PathBuf,
        /// 1-based line, when known.
        line: Option<u64>,
        /// What is wrong.
        message: String,
    },
}

impl fmt::Display for PackageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PackageError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            PackageError::Toml { path, line_col, message } => {
                write!(f, "{}", path.display())?;
                if let Some((l, c)) = line_col {
                    write!(f, ":{l}:{c}")?;
                }
                write!(f, ": {}", message.trim_end())
            }
            PackageError::Geometry(e) => write!(f, "{e}"),
            PackageError::Table { path, line, message } => {
                write!(f, "{}", path.display())?;
                if let Some(l) = line {
                    write!(f, ":{l}")?;
                }
                write!(f, ": {message}")
            }
        }
    }
}

impl std::error::Error for PackageError {}

/// A loaded package: the parsed file, its text (for locating keys) and its tables.
#[derive(Debug, Clone, PartialEq)]
pub struct Package {
    /// The package directory.
    pub dir: PathBuf,
    /// The text of `aircraft.toml`.
    pub text: String,
    /// The parsed file.
    pub file: AircraftFile,
    /// The tables, one per `[\[aero.table\]]` entry, in order.
    pub tables: Vec<CsvTable>,
    /// The thrust table (TAS \[m/s\], fraction), when the propulsion section names one.
    pub thrust_table: Option<(Vec<f64>, Vec<f64>)>,
    /// The separated-flow table of `[aero.stall] table`, when given.
    pub stall_table: Option<CsvTable>,
    /// The propeller's C_T and C_P against J, when `[propulsion.propeller] table` names one.
    pub propeller_table: Option<PropellerTable>,
    /// Every file the aircraft was read from, in the order read: what it is, exactly.
    pub sources: Vec<SourceFile>,
}

/// A file something was read from, by its bytes: its path (relative to the package, with `/`,
/// for a package's file) and the SHA-256 of its contents. Two loads from files with the same
/// paths and digests give the same result, wherever the files are.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct SourceFile {
    /// The path, relative to the package directory when under it.
    pub path: String,
    /// SHA-256 of the contents, lower-case hex.
    pub sha256: String,
}

impl SourceFile {
    /// The record of `text`, read from `path` (made relative to `dir` when under it).
    pub fn of(dir: &Path, path: &Path, text: &str) -> SourceFile {
        use sha2::Digest;
        let rel = path.strip_prefix(dir).unwrap_or(path);
        let path = rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/");
        let sha256 = sha2::Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect();
        SourceFile { path, sha256 }
    }
}

impl Package {
    /// Refuses a flat-earth frame whose x axis is not north (`[initial] frame_heading_deg` other
    /// than 0), for a peer that is sent north, east and down (`why` says which), at the key's
    /// line.
    pub fn check_north_frame(&self, why: &str) -> Result<(), PackageError> {
        let Some(h) = self.file.initial.as_ref().and_then(|i| i.get_ref().frame_heading_deg.as_ref()) else {
            return Ok(());
        };
        if *h.get_ref() == 0.0 {
            return Ok(());
        }
        Err(PackageError::Toml {
            path: self.dir.join(AIRCRAFT_TOML),
            line_col: Some(crate::given::line_col(&self.text, h.span().start)),
            message: format!(
                "[initial] frame_heading_deg = {}: {why}, so the flat-earth frame's x axis must point north (0; the runway's heading is separate)",
                h.get_ref()
            ),
        })
    }

    /// Reads `dir/aircraft.toml` and every table it names.
    pub fn load(dir: &Path) -> Result<Package, PackageError> {
        Self::load_with(dir, &|p: &Path| std::fs::read_to_string(p))
    }

    /// The embedded default aircraft (`aircraft/x2c`, compiled into the binary).
    pub fn embedded() -> Result<Package, PackageError> {
        Self::load_with(Path::new(EMBEDDED_LABEL), &read_embedded)
    }

    /// Loads a package through `read`, which maps a path under `dir` to the file's text.
    pub fn load_with(dir: &Path, read: &dyn Fn(&Path) -> std::io::Result<String>) -> Result<Package, PackageError> {
        let sources = std::cell::RefCell::new(Vec::new());
        let read = |p: &Path| -> std::io::Result<String> {
            let text = read(p)?;
            sources.borrow_mut().push(SourceFile::of(dir, p, &text));
            Ok(text)
        };
        let path = dir.join(AIRCRAFT_TOML);
        let text = read(&path).map_err(|source| PackageError::Io { path: path.clone(), source })?;
        let file: AircraftFile = toml::from_str(&text).map_err(|e| PackageError::Toml {
            path: path.clone(),
            line_col: e.span().map(|s| crate::given::line_col(&text, s.start)),
            message: e.message().to_string(),
        })?;
        if *file.format_version.get_ref() != FORMAT_VERSION {
            return Err(PackageError::Toml {
                path,
                line_col: Some(crate::given::line_col(&text, file.format_version.span().start)),
                message: format!(
                    "format_version {} is not supported; this x2c reads version {FORMAT_VERSION}",
                    file.format_version.get_ref()
                ),
            });
        }
        let table = |rel: &str| -> Result<CsvTable, PackageError> {
            let p = dir.join(rel);
            let text = read(&p).map_err(|source| PackageError::Io { path: p.clone(), source })?;
            tables::parse_csv(&text).map_err(|e| PackageError::Table {
                path: p.clone(),
                line: e.line,
                message: match &e.column {
                    Some(c) => format!("column `{c}`: {}", e.message),
                    None => e.message,
                },
            })
        };
        let tables = file.aero.table.iter().map(|entry| table(&entry.file)).collect::<Result<Vec<_>, _>>()?;
        let stall_table = match file.aero.stall.as_ref().and_then(|s| s.get_ref().table.as_ref()) {
            Some(rel) => Some(table(rel.get_ref())?),
            None => None,
        };
        let thrust_table = match file.propulsion.as_ref().and_then(|p| p.get_ref().thrust_table.as_ref()) {
            Some(f) => {
                let p = dir.join(f);
                let text = read(&p).map_err(|source| PackageError::Io { path: p.clone(), source })?;
                Some(parse_thrust_table(&p, &text)?)
            }
            None => None,
        };
        let propeller_table = match file.propulsion.as_ref().and_then(|p| p.get_ref().propeller.as_ref()) {
            Some(prop) => {
                let p = dir.join(prop.get_ref().table.get_ref());
                let text = read(&p).map_err(|source| PackageError::Io { path: p.clone(), source })?;
                Some(parse_propeller_table(&p, &text)?)
            }
            None => None,
        };
        let sources = sources.into_inner();
        Ok(Package { dir: dir.to_path_buf(), text, file, tables, thrust_table, stall_table, propeller_table, sources })
    }

    /// Reads a file of the package (a manoeuvre, say), embedded or on disk.
    pub fn read_file(&self, rel: &Path) -> std::io::Result<String> {
        let p = self.dir.join(rel);
        if self.dir == Path::new(EMBEDDED_LABEL) { read_embedded(&p) } else { std::fs::read_to_string(p) }
    }

    /// The lifting surfaces of `surfaces.toml` (kept by `x2c import` from Tornado's `geo`), or
    /// `None` for a package without one.
    pub fn surfaces(&self) -> Result<Option<Vec<surfaces::Surface>>, PackageError> {
        let rel = Path::new(surfaces::SURFACES_TOML);
        match self.read_file(rel) {
            Ok(text) => surfaces::parse(&self.dir.join(rel), &text).map(Some),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(source) => Err(PackageError::Io { path: self.dir.join(rel), source }),
        }
    }

    /// The package's `geometry.toml` (bodies, and the drag build-up's components), or `None`
    /// when it has none.
    pub fn geometry(&self) -> Result<Option<crate::drag::Geometry>, PackageError> {
        let rel = Path::new("geometry.toml");
        match self.read_file(rel) {
            Ok(text) => {
                crate::drag::geometry::parse(&self.dir.join(rel), &text).map(Some).map_err(PackageError::Geometry)
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(source) => Err(PackageError::Io { path: self.dir.join(rel), source }),
        }
    }

    /// Whether this is the embedded default.
    pub fn is_embedded(&self) -> bool {
        self.dir == Path::new(EMBEDDED_LABEL)
    }

    /// The names of the manoeuvres in the package's maneuvers/ folder.
    pub fn maneuver_names(&self) -> Vec<String> {
        if self.is_embedded() {
            return embedded_maneuvers();
        }
        let mut v: Vec<String> = std::fs::read_dir(self.dir.join("maneuvers"))
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .filter_map(|e| e.path().file_stem().map(|s| s.to_string_lossy().into_owned()))
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    /// A manoeuvre: the file `name` if it exists, else `maneuvers/NAME.toml` of the package.
    pub fn maneuver(&self, name: &str) -> Result<ManeuverFile, maneuver::ManeuverError> {
        self.maneuver_with_sources(name).map(|(m, _)| m)
    }

    /// [`Package::maneuver`], with the files it was read from (the manoeuvre's, then any it
    /// names, such as a replay's CSV), in the order read.
    pub fn maneuver_with_sources(
        &self,
        name: &str,
    ) -> Result<(ManeuverFile, Vec<SourceFile>), maneuver::ManeuverError> {
        let sources = std::cell::RefCell::new(Vec::new());
        let path = Path::new(name);
        if path.exists() {
            let text = std::fs::read_to_string(path).map_err(|e| maneuver::ManeuverError {
                path: path.to_path_buf(),
                message: format!("cannot read: {e}"),
            })?;
            sources.borrow_mut().push(SourceFile::of(&self.dir, path, &text));
            let read = |p: &Path| {
                let t = std::fs::read_to_string(p)?;
                sources.borrow_mut().push(SourceFile::of(&self.dir, p, &t));
                Ok(t)
            };
            let m = maneuver::parse(path, &text, &read)?;
            return Ok((m, sources.into_inner()));
        }
        let rel = PathBuf::from("maneuvers").join(format!("{name}.toml"));
        match self.read_file(&rel) {
            Ok(text) => {
                sources.borrow_mut().push(SourceFile::of(Path::new(""), &rel, &text));
                let read = |p: &Path| {
                    let rel = p.strip_prefix(&self.dir).unwrap_or(p);
                    let t = self.read_file(rel)?;
                    sources.borrow_mut().push(SourceFile::of(Path::new(""), rel, &t));
                    Ok(t)
                };
                let m = maneuver::parse(&self.dir.join(&rel), &text, &read)?;
                Ok((m, sources.into_inner()))
            }
            Err(_) => Err(maneuver::ManeuverError {
                path: path.to_path_buf(),
                message: format!(
                    "no such manoeuvre file, and {} has no maneuvers/{name}.toml (shipped: {})",
                    self.dir.display(),
                    self.maneuver_names().join(", ")
                ),
            }),
        }
    }
}

/// A propeller's `J,CT,CP` CSV (what `x2c propeller --out` writes): J from 0 up, strictly
/// increasing, every value finite.
pub fn parse_propeller_table(path: &Path, text: &str) -> Result<PropellerTable, PackageError> {
    let at = |line: Option<u64>, message: String| PackageError::Table { path: path.to_path_buf(), line, message };
    let bad = |e: CsvError| at(e.line, e.to_string());
    let csv = Csv::parse(text).map_err(bad)?;
    let names: Vec<String> = csv.headers().iter().map(|h| h.trim().to_ascii_uppercase()).collect();
    if names != ["J", "CT", "CP"] {
        return Err(at(
            Some(1),
            format!(
                "the columns are `{}`; a propeller table has J,CT,CP (advance ratio, thrust and power coefficients)",
                csv.headers().join(",")
            ),
        ));
    }
    if csv.len() < 2 {
        return Err(at(None, "a propeller table needs at least 2 rows".into()));
    }
    let j = csv.increasing(0).map_err(|e| at(e.line, format!("{e}: sort the rows by J, each J once")))?;
    if let Some(r) = j.iter().position(|x| *x < 0.0) {
        return Err(at(Some(csv.line(r)), format!("J = {} is negative: J runs from 0 (static) up", j[r])));
    }
    let (ct, cp) = (csv.column(1).map_err(bad)?, csv.column(2).map_err(bad)?);
    let rows: Vec<(f64, f64, f64)> = (0..j.len()).map(|r| (j[r], ct[r], cp[r])).collect();
    PropellerTable::new(&rows).map_err(|e| at(None, e.to_string()))
}

fn parse_thrust_table(path: &Path, text: &str) -> Result<(Vec<f64>, Vec<f64>), PackageError> {
    let bad = |e: CsvError| PackageError::Table { path: path.to_path_buf(), line: e.line, message: e.to_string() };
    let csv = Csv::parse(text).map_err(bad)?;
    let header = |message: String| PackageError::Table { path: path.to_path_buf(), line: Some(1), message };
    let factor = match csv.headers().first().map(String::as_str) {
        Some("tas_kts") => units::MPS_PER_KT,
        Some("tas_mps") => 1.0,
        other => return Err(header(format!("first column `{}` must be tas_kts or tas_mps", other.unwrap_or("")))),
    };
    if csv.headers().get(1).map(String::as_str) != Some("fraction") || csv.headers().len() != 2 {
        return Err(header("the columns must be the airspeed and `fraction`".into()));
    }
    if csv.len() < 2 {
        return Err(PackageError::Table {
            path: path.to_path_buf(),
            line: None,
            message: "needs at least 2 rows".into(),
        });
    }
    let xs = csv.increasing(0).map_err(bad)?.into_iter().map(|x| x * factor).collect();
    let ys = csv.column(1).map_err(bad)?;
    Ok((xs, ys))
}

/// Every file under a package directory, each as (its path relative to the package, with `/`,
/// its text), in path order. A package is text (TOML, CSV, Markdown): a file that is not is
/// refused, as is a name that is not UTF-8.
pub fn text_files(dir: &Path) -> Result<Vec<(String, String)>, PackageError> {
    let io = |path: &Path, source: std::io::Error| PackageError::Io { path: path.to_path_buf(), source };
    let invalid = |why: &str| std::io::Error::new(std::io::ErrorKind::InvalidData, why.to_string());
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).map_err(|e| io(&d, e))? {
            let p = e.map_err(|e| io(&d, e))?.path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p
                .strip_prefix(dir)
                .ok()
                .and_then(Path::to_str)
                .ok_or_else(|| io(&p, invalid("not a UTF-8 path under the package")))?;
            let text = std::fs::read_to_string(&p).map_err(|e| io(&p, e))?;
            out.push((rel.replace('\\', "/"), text));
        }
    }
    out.sort();
    Ok(out)
}
