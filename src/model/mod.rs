//! The aircraft's 3-D shape, built from the package's geometry: each lifting surface of
//! `surfaces.toml` lofted partition by partition from its airfoil, every flap a separate part cut
//! along its hinge line. Pure geometry in body axes (x forward, y right, z down, m); writers
//! (AC3D for FlightGear) turn it into files.
//!
//! A partition's chord points follow Tornado's own construction (its `geosetup`): the untwisted
//! tip leading edge sits `0.25 c_root + b tan(sweep) - 0.25 c_tip` aft of the root's, `b cos(dihedral)`
//! outboard and `b sin(dihedral)` up, and twist moves each chord point by Tornado's offsets about
//! the local quarter chord. A flap's hinge runs through the points `1 - fc` of the twisted chord
//! from the leading edge at the root and the tip, as Tornado's `drawhinge`.
//!
//! Each part is closed (watertight: every edge shared by exactly two triangles) and its triangles
//! wind counter-clockwise seen from outside (the enclosed volume is positive).

use crate::package::surfaces::{Partition, Surface};

/// A closed triangle mesh.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertices, body axes \[m\].
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// What moves a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Fixed to the airframe.
    Fixed,
    /// A flap turning about its hinge line: from `hinge_m[0]` (inboard) to `hinge_m[1]`.
    /// A positive deflection turns it right-handed about that axis (trailing edge down on a
    /// wing's right half).
    Hinged {
        /// The hinge line's ends, body axes \[m\].
        hinge_m: [[f64; 3]; 2],
        /// Deflected alike on both halves (`true`) or opposite (an aileron).
        symmetric: bool,
    },
}

/// One part of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Its name (`surface1-partition3-flap-right`).
    pub name: String,
    /// The surface (0-based, the order of `surfaces.toml`) and partition it belongs to.
    pub surface: usize,
    /// See [`Part::surface`].
    pub partition: usize,
    /// Its mesh.
    pub mesh: Mesh,
    /// How it moves.
    pub motion: Motion,
    /// The unit normal of its partition's plane (up for a wing), body axes: the planform is its
    /// projection on this plane.
    pub plane_normal: [f64; 3],
    /// On the mirrored (left) half.
    pub mirrored: bool,
}

/// Chordwise stations per side of an airfoil section (cosine spaced).
pub const STATIONS: usize = 24;

/// The thickness ratio of a section whose airfoil gives none (Tornado's `0`, a flat plate, or an
/// airfoil file x2c does not read): a NACA 0008.
pub const DEFAULT_THICKNESS: f64 = 0.08;

/// A NACA four-digit section (`4412`): maximum camber, its position (chord fractions) and the
/// thickness ratio; anything else is a flat plate of [`DEFAULT_THICKNESS`].
pub fn naca4(name: &str) -> (f64, f64, f64) {
    let n = name.trim().trim_start_matches("naca").trim_start_matches("NACA").trim();
    let digits: Vec<u32> = n.chars().filter_map(|c| c.to_digit(10)).collect();
    if n.len() == 4 && digits.len() == 4 {
        let m = f64::from(digits[0]) / 100.0;
        let p = f64::from(digits[1]) / 10.0;
        let t = f64::from(digits[2] * 10 + digits[3]) / 100.0;
        if t > 0.0 {
            return (m, if m > 0.0 { p.max(0.1) } else { 0.0 }, t);
        }
        return (m, p, DEFAULT_THICKNESS);
    }
    (0.0, 0.0, DEFAULT_THICKNESS)
}

/// Camber and half thickness (chord fractions) at `x` (0 leading edge, 1 trailing edge), NACA's
/// formulas with the closed trailing edge (-0.1036).
fn section(m: f64, p: f64, t: f64, x: f64) -> (f64, f64) {
    let yt = 5.0 * t * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3) - 0.1036 * x.powi(4));
    let yc = if m == 0.0 || p <= 0.0 {
        0.0
    } else if x < p {
        m / (p * p) * (2.0 * p * x - x * x)
    } else {
        m / ((1.0 - p) * (1.0 - p)) * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x)
    };
    (yc, yt.max(0.0))
}

/// One partition's root and tip chords in Tornado's axes (x aft, y right, z up), from its root
/// leading edge `o` and root chord `c`: a point at chord fraction `x` of the root (`tip` false)
/// or tip chord, twisted.
struct Chords<'a> {
    o: [f64; 3],
    c: f64,
    p: &'a Partition,
}

impl Chords<'_> {
    fn point(&self, tip: bool, x: f64) -> [f64; 3] {
        let p = self.p;
        let (sg, cg) = p.dihedral_rad.sin_cos();
        let cs = p.sweep_rad.cos();
        let (chord, le) = if tip {
            let ct = self.c * p.taper;
            let dx = 0.25 * self.c + p.span_m * p.sweep_rad.tan() - 0.25 * ct;
            (ct, [self.o[0] + dx, self.o[1] + p.span_m * cg, self.o[2] + p.span_m * sg])
        } else {
            (self.c, self.o)
        };
        let th = p.twist_rad[usize::from(tip)];
        // the distance ahead of the local quarter chord, and Tornado's twist offsets
        let lem = (0.25 - x) * chord;
        [le[0] + x * chord + (1.0 - th.cos()) * cs * lem, le[1] - th.sin() * sg * cs * lem, le[2] + th.sin() * cg * lem]
    }

    /// The partition's upward normal (Tornado's axes).
    fn normal(&self) -> [f64; 3] {
        let (sg, cg) = self.p.dihedral_rad.sin_cos();
        [0.0, -sg, cg]
    }

    /// The next partition's root leading edge: this one's untwisted tip leading edge.
    fn next_root(&self) -> ([f64; 3], f64) {
        let p = self.p;
        let ct = self.c * p.taper;
        let (sg, cg) = p.dihedral_rad.sin_cos();
        let dx = 0.25 * self.c + p.span_m * p.sweep_rad.tan() - 0.25 * ct;
        ([self.o[0] + dx, self.o[1] + p.span_m * cg, self.o[2] + p.span_m * sg], ct)
    }
}

/// Tornado's axes (relative to the apex) to body axes.
fn body(apex: &[f64; 3], t: [f64; 3]) -> [f64; 3] {
    [apex[0] - t[0], apex[1] + t[1], apex[2] - t[2]]
}

/// Cosine-spaced stations from `a` to `b` (chord fractions), both included.
fn stations(a: f64, b: f64, n: usize) -> Vec<f64> {
    let f = |k: usize| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos());
    // spaced over the whole chord, then the part's ends put in exactly
    let mut xs: Vec<f64> = (0..=n).map(f).filter(|&x| x > a + 1e-6 && x < b - 1e-6).collect();
    xs.insert(0, a);
    xs.push(b);
    xs
}

/// The closed loft of chord fractions `a..b` of one partition, in Tornado's axes about the
/// apex: a loop of vertices at the root and at the tip, the sides between them, and the two caps.
fn loft(ch: &Chords<'_>, airfoil: [&str; 2], a: f64, b: f64, apex: &[f64; 3]) -> Mesh {
    let xs = stations(a, b, STATIONS);
    let n = ch.normal();
    let mut mesh = Mesh::default();
    // per end: the loop's vertex indices, and the (upper, lower) index per station
    struct End {
        lp: Vec<u32>,
        pairs: Vec<(u32, u32)>,
    }
    let mut ends: Vec<End> = Vec::new();
    for tip in [false, true] {
        let (m, p, t) = naca4(airfoil[usize::from(tip)]);
        let chord = if tip { ch.c * ch.p.taper } else { ch.c };
        let mut pairs = Vec::with_capacity(xs.len());
        for &x in &xs {
            let (yc, yt) = section(m, p, t, x);
            let c = ch.point(tip, x);
            let at = |d: f64| body(apex, [c[0] + n[0] * d * chord, c[1] + n[1] * d * chord, c[2] + n[2] * d * chord]);
            let up = mesh.vertices.len() as u32;
            mesh.vertices.push(at(yc + yt));
            // the leading edge and the closed trailing edge are single points
            let lo = if x > 0.0 && x < 1.0 {
                mesh.vertices.push(at(yc - yt));
                up + 1
            } else {
                up
            };
            pairs.push((up, lo));
        }
        // the loop: upper surface forward to aft, lower surface back
        let mut lp: Vec<u32> = pairs.iter().map(|q| q.0).collect();
        lp.extend(pairs.iter().rev().filter(|q| q.1 != q.0).map(|q| q.1));
        ends.push(End { lp, pairs });
    }
    let (root, tip) = (&ends[0], &ends[1]);
    let k = root.lp.len();
    // sides: the loops have the same length (the same stations are single at both ends)
    for i in 0..k.min(tip.lp.len()) {
        let j = (i + 1) % k;
        let (a0, a1, b0, b1) = (root.lp[i], root.lp[j], tip.lp[i], tip.lp[j]);
        mesh.triangles.push([a0, a1, b1]);
        mesh.triangles.push([a0, b1, b0]);
    }
    // caps: strips between upper and lower at each station
    for (pairs, flip) in [(&root.pairs, false), (&tip.pairs, true)] {
        for w in pairs.windows(2) {
            let ((u0, l0), (u1, l1)) = (w[0], w[1]);
            let mut tris = Vec::new();
            if u0 != l0 {
                tris.push([u0, l0, u1]);
            }
            if u1 != l1 {
                tris.push([l0, l1, u1]);
            }
            for t in tris {
                mesh.triangles.push(if flip { [t[0], t[2], t[1]] } else { t });
            }
        }
    }
    // degenerate side triangles (at a single leading or trailing edge point) are dropped
    mesh.triangles.retain(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    orient_outward(&mut mesh);
    mesh
}

/// The volume a closed mesh encloses (positive when it winds outward) \[m^3\].
pub fn signed_volume_m3(m: &Mesh) -> f64 {
    let v = |i: u32| m.vertices.get(i as usize).copied().unwrap_or([0.0; 3]);
    m.triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum()
}

fn orient_outward(m: &mut Mesh) {
    if signed_volume_m3(m) < 0.0 {
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
    }
}

fn mirror(m: &Mesh) -> Mesh {
    Mesh {
        vertices: m.vertices.iter().map(|v| [v[0], -v[1], v[2]]).collect(),
        // a mirror image winds the other way
        triangles: m.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect(),
    }
}

/// The parts of every lifting surface: per partition its fixed part and its flap, each mirrored
/// for a symmetric surface.
pub fn lifting_parts(surfaces: &[Surface]) -> Vec<Part> {
    let mut parts = Vec::new();
    for (s, w) in surfaces.iter().enumerate() {
        let (mut o, mut c) = ([0.0; 3], w.root_chord_m);
        for (j, p) in w.partitions.iter().enumerate() {
            let ch = Chords { o, c, p };
            let foil = [p.airfoil[0].as_str(), p.airfoil[1].as_str()];
            let nt = ch.normal();
            let normal = [-nt[0], nt[1], -nt[2]];
            let name = format!("surface{}-partition{}", s + 1, j + 1);
            let mut pieces = Vec::new();
            match &p.flap {
                None => pieces.push((name.clone(), loft(&ch, foil, 0.0, 1.0, &w.apex_m), Motion::Fixed)),
                Some(f) => {
                    let xh = 1.0 - f.chord_fraction;
                    pieces.push((name.clone(), loft(&ch, foil, 0.0, xh, &w.apex_m), Motion::Fixed));
                    let hinge = [body(&w.apex_m, ch.point(false, xh)), body(&w.apex_m, ch.point(true, xh))];
                    pieces.push((
                        format!("{name}-flap"),
                        loft(&ch, foil, xh, 1.0, &w.apex_m),
                        Motion::Hinged { hinge_m: hinge, symmetric: f.symmetric },
                    ));
                }
            }
            for (pname, mesh, motion) in pieces {
                if w.symmetric {
                    let mm = mirror(&mesh);
                    let mmotion = match motion {
                        // the mirrored hinge, inboard to outboard
                        Motion::Hinged { hinge_m, symmetric } => {
                            Motion::Hinged { hinge_m: hinge_m.map(|h| [h[0], -h[1], h[2]]), symmetric }
                        }
                        Motion::Fixed => Motion::Fixed,
                    };
                    parts.push(Part {
                        name: format!("{pname}-left"),
                        surface: s,
                        partition: j,
                        mesh: mm,
                        motion: mmotion,
                        plane_normal: [normal[0], -normal[1], normal[2]],
                        mirrored: true,
                    });
                }
                let suffix = if w.symmetric { "-right" } else { "" };
                parts.push(Part {
                    name: format!("{pname}{suffix}"),
                    surface: s,
                    partition: j,
                    mesh,
                    motion,
                    plane_normal: normal,
                    mirrored: false,
                });
            }
            (o, c) = ch.next_root();
        }
    }
    parts
}
