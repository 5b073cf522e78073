//! Tornado's lifting geometry (`geo`), read and checked, still in Tornado's axes (x aft, y
//! starboard, z up, from the geometry origin) and units (m, rad).
//!
//! Tornado builds each wing from its apex (`startx`, `starty`, `startz`: the root chord's leading
//! edge) partition by partition: partition `t` of wing `s` has the span `b(s,t)` measured along
//! its dihedral `dihed(s,t)` (so its tip is `b cos(dihed)` outboard and `b sin(dihed)` up), the
//! taper `T(s,t)` (tip chord over root chord; chords are streamwise), the quarter-chord sweep
//! `SW(s,t)`, the twist `TW(s,t,1..2)` at its root and tip (about the local quarter chord,
//! positive nose up), and a trailing-edge flap over its whole span when `flapped(s,t)` is 1, of
//! `fc(s,t)` of the local chord, deflected alike on the mirrored half when `fsym(s,t)` is 1 and
//! opposite when 0. The next partition starts at this one's untwisted tip leading edge. A wing
//! with `symetric(s)` 1 is mirrored in y = 0.

use mat5::Array;

/// The most wings, and partitions per wing, read (Tornado's own input allows far fewer).
pub const MAX_WINGS: usize = 64;
/// See [`MAX_WINGS`].
pub const MAX_PARTITIONS: usize = 64;

/// One wing (a lifting surface: wing, tail, fin).
#[derive(Debug, Clone, PartialEq)]
pub struct TornadoWing {
    /// `symetric`: mirrored in y = 0.
    pub symmetric: bool,
    /// `startx`, `starty`, `startz`: the root leading edge, Tornado's axes \[m\].
    pub apex_m: [f64; 3],
    /// `c`: the root chord \[m\].
    pub root_chord_m: f64,
    /// Its partitions, root to tip (frame-free: the same in body axes).
    pub partitions: Vec<crate::Partition>,
}

/// What is wrong with a `geo`: the field (MATLAB's 1-based indices) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct GeoError {
    /// The field, `geo.c(2)`.
    pub field: String,
    /// Why it cannot be used.
    pub message: String,
}

impl std::fmt::Display for GeoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// A numeric field of `geo` with its dimensions.
struct Field<'a> {
    name: &'static str,
    dims: &'a [usize],
    values: Vec<f64>,
}

impl Field<'_> {
    fn err(&self, index: &[usize], message: impl Into<String>) -> GeoError {
        let at: Vec<String> = index.iter().map(|i| (i + 1).to_string()).collect();
        GeoError { field: format!("geo.{}({})", self.name, at.join(",")), message: message.into() }
    }

    /// Element (i, j, k), MATLAB's column-major order, 0-based; missing dimensions are 1.
    fn at(&self, index: &[usize]) -> Result<f64, GeoError> {
        let mut flat = 0usize;
        let mut stride = 1usize;
        for (d, &i) in index.iter().enumerate() {
            let n = self.dims.get(d).copied().unwrap_or(1);
            if i >= n {
                return Err(self.err(index, format!("missing: the field is {}", dims_text(self.dims))));
            }
            flat += i * stride;
            stride = stride.saturating_mul(n);
        }
        let v = self.values.get(flat).copied().ok_or_else(|| self.err(index, "missing"))?;
        if !v.is_finite() {
            return Err(self.err(index, "not a finite number"));
        }
        Ok(v)
    }

    /// Element (s) of a per-wing vector (1 x nwing or nwing x 1).
    fn of_wing(&self, s: usize) -> Result<f64, GeoError> {
        if self.dims.iter().filter(|&&n| n > 1).count() > 1 {
            return Err(
                self.err(&[s], format!("a vector of one value per wing was expected, not {}", dims_text(self.dims)))
            );
        }
        let v = self.values.get(s).copied().ok_or_else(|| self.err(&[s], "missing"))?;
        if !v.is_finite() {
            return Err(self.err(&[s], "not a finite number"));
        }
        Ok(v)
    }
}

fn dims_text(dims: &[usize]) -> String {
    dims.iter().map(usize::to_string).collect::<Vec<_>>().join("x")
}

fn field<'a>(geo: &'a Array, name: &'static str) -> Result<Field<'a>, GeoError> {
    let a = geo.field(name).ok_or_else(|| GeoError { field: format!("geo.{name}"), message: "missing".into() })?;
    let values = a.as_f64().map(<[f64]>::to_vec).ok_or_else(|| GeoError {
        field: format!("geo.{name}"),
        message: format!("{} where numbers were expected", a.describe()),
    })?;
    Ok(Field { name, dims: &a.dims, values })
}

fn flag(f: &Field<'_>, index: &[usize], v: f64) -> Result<bool, GeoError> {
    match v {
        0.0 => Ok(false),
        1.0 => Ok(true),
        _ => Err(f.err(index, format!("{v}: 0 or 1 was expected"))),
    }
}

/// The foil name at (s, t, side), or "0" (a flat plate) where the cell is empty.
fn foil(geo: &Array, s: usize, t: usize, side: usize) -> String {
    let Some(cells) = geo.field("foil") else { return "0".into() };
    let dims = &cells.dims;
    let (n0, n1) = (dims.first().copied().unwrap_or(1), dims.get(1).copied().unwrap_or(1));
    let flat = s + t * n0 + side * n0 * n1;
    cells
        .cells()
        .and_then(|c| c.get(flat))
        .and_then(Array::as_string)
        .map(|n| n.trim().to_string())
        .filter(|n| !n.is_empty())
        .unwrap_or_else(|| "0".into())
}

/// Reads and checks `geo`'s lifting surfaces: what Tornado itself would refuse (a chord, span or
/// taper that is not positive, a NaN, a flap chord outside 0..1, a sweep of 89 deg or more) is an
/// error naming the field.
pub fn read_geometry(geo: &Array) -> Result<Vec<TornadoWing>, GeoError> {
    let nwing = field(geo, "nwing")?;
    let n = nwing.at(&[0])?;
    if !(n >= 1.0 && n <= MAX_WINGS as f64 && n.fract() == 0.0) {
        return Err(nwing.err(&[0], format!("{n}: a whole number of wings from 1 to {MAX_WINGS} was expected")));
    }
    let n = n as usize;
    let [nelem, symetric, startx, starty, startz, c] =
        ["nelem", "symetric", "startx", "starty", "startz", "c"].map(|k| field(geo, k));
    let (nelem, symetric, startx, starty, startz, c) = (nelem?, symetric?, startx?, starty?, startz?, c?);
    let [b, taper, sw, dihed, tw, flapped, fc, fsym] =
        ["b", "T", "SW", "dihed", "TW", "flapped", "fc", "fsym"].map(|k| field(geo, k));
    let (b, taper, sw, dihed, tw, flapped, fc, fsym) = (b?, taper?, sw?, dihed?, tw?, flapped?, fc?, fsym?);
    let mut wings = Vec::with_capacity(n);
    for s in 0..n {
        let parts = nelem.of_wing(s)?;
        if !(parts >= 1.0 && parts <= MAX_PARTITIONS as f64 && parts.fract() == 0.0) {
            return Err(nelem.err(&[s], format!("{parts}: a whole number of partitions from 1 to {MAX_PARTITIONS}")));
        }
        let root_chord_m = c.of_wing(s)?;
        if root_chord_m <= 0.0 {
            return Err(c.err(&[s], format!("{root_chord_m} m: a chord must be positive")));
        }
        let sym = symetric.of_wing(s)?;
        let mut partitions = Vec::with_capacity(parts as usize);
        for t in 0..parts as usize {
            let at = [s, t];
            let span_m = b.at(&at)?;
            if span_m <= 0.0 {
                return Err(b.err(&at, format!("{span_m} m: a partition's span must be positive")));
            }
            let tp = taper.at(&at)?;
            if tp <= 0.0 {
                return Err(taper.err(&at, format!("{tp}: the taper (tip over root chord) must be positive")));
            }
            let sweep_rad = sw.at(&at)?;
            if sweep_rad.abs() >= 89f64.to_radians() {
                return Err(sw.err(&at, format!("{:.1} deg: a sweep of 89 deg or more", sweep_rad.to_degrees())));
            }
            let dihedral_rad = dihed.at(&at)?;
            let twist_rad = [tw.at(&[s, t, 0])?, tw.at(&[s, t, 1])?];
            let flap = if flag(&flapped, &at, flapped.at(&at)?)? {
                let f = fc.at(&at)?;
                if !(f > 0.0 && f < 1.0) {
                    return Err(fc.err(&at, format!("{f}: a flap's chord fraction must be between 0 and 1")));
                }
                Some(crate::Flap { chord_fraction: f, symmetric: flag(&fsym, &at, fsym.at(&at)?)? })
            } else {
                None
            };
            partitions.push(crate::Partition {
                span_m,
                taper: tp,
                sweep_rad,
                dihedral_rad,
                twist_rad,
                airfoil: [foil(geo, s, t, 0), foil(geo, s, t, 1)],
                flap,
            });
        }
        wings.push(TornadoWing {
            symmetric: flag(&symetric, &[s], sym)?,
            apex_m: [startx.of_wing(s)?, starty.of_wing(s)?, startz.of_wing(s)?],
            root_chord_m,
            partitions,
        });
    }
    Ok(wings)
}

/// Tornado's partition area, `b c_root (1 + T) / 2` in the partition's own plane (`b` along
/// the dihedral), doubled for a mirrored wing \[m^2\].
pub fn wing_area_m2(w: &TornadoWing) -> f64 {
    let mut c = w.root_chord_m;
    let mut area = 0.0;
    for p in &w.partitions {
        area += p.span_m * c * (1.0 + p.taper) / 2.0;
        c *= p.taper;
    }
    if w.symmetric { 2.0 * area } else { area }
}
