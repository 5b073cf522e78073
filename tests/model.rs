//! The 3-D model built from the package's lifting surfaces: closed parts wound outward, the
//! span and every partition's planform area against Tornado's, every flap a part hinged on its
//! partition's hinge line.

use std::collections::HashMap;
use x2c::model::{Motion, lifting_parts, signed_volume_m3};
use x2c::package::Package;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[test]
fn every_part_is_closed_and_wound_outward() {
    let surfaces = Package::embedded().unwrap().surfaces().unwrap().unwrap();
    let parts = lifting_parts(&surfaces);
    for p in &parts {
        // each directed edge once, its reverse once: closed and consistently wound
        let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
        for t in &p.mesh.triangles {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1, "{}: edge {a}-{b} used {n} times one way", p.name);
            assert_eq!(edges.get(&(b, a)), Some(&1), "{}: edge {a}-{b} is open", p.name);
        }
        assert!(signed_volume_m3(&p.mesh) > 0.0, "{}: wound inward", p.name);
    }
}

#[test]
fn span_and_planform_areas_match_tornado() {
    let pkg = Package::embedded().unwrap();
    let surfaces = pkg.surfaces().unwrap().unwrap();
    let ac = pkg.aircraft().unwrap();
    let parts = lifting_parts(&surfaces);
    // the wing's span (surface 1): Tornado's b_ref is measured along the dihedral, the mesh's
    // extent across y; the X-2C's outer panels have 3 deg of it
    let ys = parts.iter().filter(|p| p.surface == 0).flat_map(|p| p.mesh.vertices.iter().map(|v| v[1]));
    let (lo, hi) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    let b_ref = ac.reference.span_m;
    assert!(((hi - lo) - b_ref).abs() < 0.01 * b_ref, "span {} m vs Tornado's {b_ref} m", hi - lo);
    println!("FIGURE model span {:.4} m, Tornado's b_ref {b_ref:.4} m", hi - lo);
    let mut worst = 0.0f64;
    // each partition's planform: its parts projected on its plane (each point covered by the
    // upper and the lower surface), against Tornado's b c (1 + T) / 2
    for (s, w) in surfaces.iter().enumerate() {
        let mut c = w.root_chord_m;
        for (j, p) in w.partitions.iter().enumerate() {
            let tornado = p.span_m * c * (1.0 + p.taper) / 2.0;
            c *= p.taper;
            for mirrored in [false, true] {
                let of: Vec<_> =
                    parts.iter().filter(|q| q.surface == s && q.partition == j && q.mirrored == mirrored).collect();
                if of.is_empty() {
                    assert!(mirrored && !w.symmetric);
                    continue;
                }
                let mut area = 0.0;
                for q in &of {
                    let n = q.plane_normal;
                    for t in &q.mesh.triangles {
                        let v = |i: u32| q.mesh.vertices[i as usize];
                        let a = cross(sub(v(t[1]), v(t[0])), sub(v(t[2]), v(t[0])));
                        area += 0.25 * (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]).abs();
                    }
                }
                worst = worst.max((area / tornado - 1.0).abs());
                assert!(
                    (area - tornado).abs() < 0.02 * tornado,
                    "surface {} partition {} ({}): planform {area} m^2 vs Tornado's {tornado}",
                    s + 1,
                    j + 1,
                    if mirrored { "left" } else { "right" }
                );
            }
        }
    }
    println!("FIGURE model planform areas within {:.3} % of Tornado's partition areas", 100.0 * worst);
}

#[test]
fn every_flap_is_a_part_hinged_on_its_hinge_line() {
    let surfaces = Package::embedded().unwrap().surfaces().unwrap().unwrap();
    let parts = lifting_parts(&surfaces);
    for (s, w) in surfaces.iter().enumerate() {
        // the partitions' root leading edges and chords, Tornado's axes (x aft, z up) from the apex
        let (mut o, mut c) = ([0.0f64; 3], w.root_chord_m);
        for (j, p) in w.partitions.iter().enumerate() {
            let (sg, cg) = p.dihedral_rad.sin_cos();
            let ct = c * p.taper;
            let tip_le = [
                o[0] + 0.25 * c + p.span_m * p.sweep_rad.tan() - 0.25 * ct,
                o[1] + p.span_m * cg,
                o[2] + p.span_m * sg,
            ];
            if let Some(f) = &p.flap {
                // untwisted here (the X-2C's twist is zero): the hinge at 1 - fc of each chord
                assert!(p.twist_rad == [0.0, 0.0]);
                let to_body = |t: [f64; 3]| [w.apex_m[0] - t[0], w.apex_m[1] + t[1], w.apex_m[2] - t[2]];
                let root_h = to_body([o[0] + (1.0 - f.chord_fraction) * c, o[1], o[2]]);
                let tip_h = to_body([tip_le[0] + (1.0 - f.chord_fraction) * ct, tip_le[1], tip_le[2]]);
                let hinged: Vec<_> = parts
                    .iter()
                    .filter(|q| q.surface == s && q.partition == j)
                    .filter_map(|q| match q.motion {
                        Motion::Hinged { hinge_m, .. } => Some((q.mirrored, hinge_m)),
                        Motion::Fixed => None,
                    })
                    .collect();
                assert_eq!(hinged.len(), if w.symmetric { 2 } else { 1 }, "surface {} partition {}", s + 1, j + 1);
                for (mirrored, h) in hinged {
                    let m = |v: [f64; 3]| if mirrored { [v[0], -v[1], v[2]] } else { v };
                    for (got, want) in [(h[0], m(root_h)), (h[1], m(tip_h))] {
                        let d = sub(got, want);
                        let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                        assert!(dist < 1e-3, "surface {} partition {}: hinge {got:?} vs {want:?}", s + 1, j + 1);
                    }
                }
            }
            o = tip_le;
            c = ct;
        }
    }
}

#[test]
fn export_flightgear_writes_the_aircraft_and_needs_the_geometry() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("fg");
    let x2c = || std::process::Command::new(env!("CARGO_BIN_EXE_x2c"));
    let o = x2c().args(["export", "flightgear", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = out.join("Aircraft/x2c");
    for f in ["Models/x2c.ac", "Models/x2c.xml", "x2c-set.xml"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let set = std::fs::read_to_string(dir.join("x2c-set.xml")).unwrap();
    assert!(set.contains("<flight-model>null</flight-model>") && set.contains("x2c R/C field"));
    // nothing is overwritten without --force
    let o = x2c().args(["export", "flightgear", "--out"]).arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    // a package without its lifting geometry: a clear error
    let pkg = tmp.path().join("nogeo");
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft/x2c");
    copy_dir(&src, &pkg);
    std::fs::remove_file(pkg.join("surfaces.toml")).unwrap();
    let o = x2c().args(["export", "flightgear"]).arg(&pkg).arg("--out").arg(tmp.path().join("fg2")).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("has no surfaces.toml") && err.contains("x2c import"), "{err}");
}

fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let q = to.join(p.file_name().unwrap());
        if p.is_dir() { copy_dir(&p, &q) } else { std::fs::copy(&p, &q).map(|_| ()).unwrap() }
    }
}
