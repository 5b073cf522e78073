//! Zero-lift drag by the USAF DATCOM component build-up (thesis eqs. 13-17). Pure functions:
//! a [`Geometry`] in SI goes in, a [`Breakdown`] per component comes out.
//!
//! - lifting surfaces: `CD0 = R_wf R_LS C_f (1 + L' t/c + 100 (t/c)^4) S_wet / S_ref`, with
//!   `L' = 1.2` when the maximum thickness is at or aft of 30 % chord, else 2.0 (DATCOM
//!   4.1.5.1), `R_wf = 1` for the tails;
//! - bodies: `CD0 = R_wf C_f (1 + 60 / (l/d)^3 + 0.0025 l/d) S_wet / S_ref` (DATCOM 4.2.3.1);
//! - landing gear: 0.004 per leg (the thesis, eq. 17);
//! - total: the sum times the allowance (1.1 in the thesis) for what is not accounted for.

pub mod geometry;

use crate::atmos::{AltitudeKind, us76};
use std::fmt;

/// Skin-friction law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Friction {
    /// Laminar flat plate, Blasius: `C_f = 1.328 / sqrt(Re)` (the thesis's eq. 15).
    Laminar,
    /// Turbulent flat plate, Prandtl-Schlichting: `C_f = 0.455 / (log10 Re)^2.58`.
    Turbulent,
    /// Laminar up to `x_tr` (fraction of the reference length), turbulent after, by the
    /// classical composite: `C_f = C_f,turb(Re) - (Re_tr / Re) (C_f,turb(Re_tr) - C_f,lam(Re_tr))`
    /// with `Re_tr = x_tr Re` (Schlichting, "Boundary-Layer Theory", ch. 21).
    Mixed {
        /// Transition point, fraction of the reference length, 0..1.
        x_transition: f64,
    },
}

impl Friction {
    /// The mean skin-friction coefficient at Reynolds number `re`.
    pub fn cf(self, re: f64) -> f64 {
        let lam = |r: f64| 1.328 / r.sqrt();
        let turb = |r: f64| 0.455 / r.log10().powf(2.58);
        match self {
            Friction::Laminar => lam(re),
            Friction::Turbulent => turb(re),
            Friction::Mixed { x_transition } => {
                let re_tr = x_transition * re;
                if re_tr <= 0.0 { turb(re) } else { turb(re) - (re_tr / re) * (turb(re_tr) - lam(re_tr)) }
            }
        }
    }

    /// A short name for reports.
    pub fn describe(self) -> String {
        match self {
            Friction::Laminar => "laminar (Blasius 1.328/sqrt Re)".into(),
            Friction::Turbulent => "turbulent (Prandtl-Schlichting 0.455/(log10 Re)^2.58)".into(),
            Friction::Mixed { x_transition } => {
                format!("mixed, transition at {:.0} % of the length", 100.0 * x_transition)
            }
        }
    }
}

/// What a component is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// The wing (gets R_wf).
    Wing,
    /// A horizontal tail.
    HorizontalTail,
    /// A vertical tail.
    VerticalTail,
    /// The fuselage (gets R_wf).
    Fuselage,
    /// Another body (boom, pod, nacelle).
    Body,
}

impl Kind {
    /// Whether it is a lifting surface.
    pub fn is_surface(self) -> bool {
        matches!(self, Kind::Wing | Kind::HorizontalTail | Kind::VerticalTail)
    }
}

/// Shape data of a component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A lifting surface.
    Surface {
        /// Wetted area of one \[m^2\].
        wetted_area_m2: f64,
        /// Mean aerodynamic chord: the reference length of its Reynolds number \[m\].
        mac_m: f64,
        /// Thickness ratio t/c.
        thickness_ratio: f64,
        /// Chordwise position of maximum thickness, fraction of the chord.
        x_max_thickness: f64,
        /// R_LS, the lifting-surface correction factor.
        r_ls: f64,
    },
    /// A body of revolution (or near one).
    Body {
        /// Wetted area of one \[m^2\].
        wetted_area_m2: f64,
        /// Length, the reference length of its Reynolds number \[m\].
        length_m: f64,
        /// Maximum diameter \[m\].
        max_diameter_m: f64,
    },
}

/// A lifting surface's section lift limits, for the 3-D CL_max estimate of `x2c stall`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionLift {
    /// The airfoil's maximum lift coefficient at the flight Reynolds number.
    pub cl_max: f64,
    /// Its minimum (negative-stall) lift coefficient, when given.
    pub cl_min: Option<f64>,
    /// Sweep of the quarter-chord line \[rad\].
    pub sweep_quarter_chord_rad: f64,
}

/// One component.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Name for the report.
    pub name: String,
    /// Kind.
    pub kind: Kind,
    /// How many identical ones (the X-2C has two fins and two booms).
    pub count: u32,
    /// Shape.
    pub shape: Shape,
    /// Wing-fuselage interference factor (1 for tails and other bodies).
    pub r_wf: f64,
    /// The section's maximum lift, for `x2c stall` (lifting surfaces that give it).
    pub section_lift: Option<SectionLift>,
    /// Skin-friction law.
    pub friction: Friction,
    /// A body's nose on its axis, body axes from the moment reference point \[m\], for the 3-D
    /// model (with `count` 2 the right one; the left one is its mirror image).
    pub nose_position_m: Option<[f64; 3]>,
}

/// A validated geometry in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Reference (wing) area \[m^2\].
    pub reference_area_m2: f64,
    /// Flight altitude \[m\] (geometric) for the Reynolds numbers.
    pub altitude_m: f64,
    /// True airspeed \[m/s\].
    pub tas_mps: f64,
    /// Components.
    pub components: Vec<Component>,
    /// Landing-gear legs.
    pub gear_legs: u32,
    /// CD0 per gear leg.
    pub gear_cd0_per_leg: f64,
    /// The allowance factor on the sum.
    pub allowance: f64,
}

/// One line of the breakdown.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Component name.
    pub name: String,
    /// How many.
    pub count: u32,
    /// Reynolds number on its reference length.
    pub reynolds: f64,
    /// Skin friction.
    pub cf: f64,
    /// Form factor.
    pub form_factor: f64,
    /// Interference times surface correction (R_wf R_LS, or R_wf).
    pub factors: f64,
    /// Wetted area of all of them over the reference area.
    pub swet_over_sref: f64,
    /// The CD0 contribution.
    pub cd0: f64,
    /// The friction law used.
    pub friction: Friction,
}

/// The build-up.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakdown {
    /// Components, in file order.
    pub lines: Vec<Line>,
    /// Landing gear.
    pub gear_cd0: f64,
    /// Sum before the allowance.
    pub sum: f64,
    /// The allowance factor.
    pub allowance: f64,
    /// Total CD0.
    pub total: f64,
    /// Kinematic viscosity used \[m^2/s\].
    pub kinematic_viscosity_m2_s: f64,
}

/// DATCOM's airfoil thickness-location parameter: 1.2 for maximum thickness at or aft of 30 %
/// chord, 2.0 ahead of it.
pub fn thickness_location_parameter(x_max_thickness: f64) -> f64 {
    if x_max_thickness >= 0.3 { 1.2 } else { 2.0 }
}

/// The lifting-surface form factor `1 + L' t/c + 100 (t/c)^4`.
pub fn surface_form_factor(thickness_ratio: f64, x_max_thickness: f64) -> f64 {
    1.0 + thickness_location_parameter(x_max_thickness) * thickness_ratio + 100.0 * thickness_ratio.powi(4)
}

/// The body form factor `1 + 60/(l/d)^3 + 0.0025 l/d`.
pub fn body_form_factor(fineness: f64) -> f64 {
    1.0 + 60.0 / fineness.powi(3) + 0.0025 * fineness
}

/// R_LS at Mach 0.25 and below against the cosine of the sweep of the maximum-thickness line:
/// a fifth-order fit to the M = 0.25 curve of Roskam, "Airplane Design" Part VI, fig. 4.2
/// (DATCOM fig. 4.1.5.1-28b), digitized; valid for cos(sweep) 0.5..1, clamped there. Unswept it
/// gives 1.067.
pub fn r_ls_low_speed(sweep_max_thickness_rad: f64) -> f64 {
    const C: [f64; 6] = [
        -4.436_374_887_567_9,
        37.451_535_876_925_1,
        -108.695_802_355_382_6,
        157.832_760_772_151_6,
        -111.949_423_079_870_3,
        30.864_012_187_832_6,
    ];
    let x = sweep_max_thickness_rad.cos().clamp(0.5, 1.0);
    C.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// Lifting-surface wetted area from its exposed planform area (Raymer, "Aircraft Design",
/// eq. 7.10-7.11): `S_wet = S_exposed (1.977 + 0.52 t/c)`, or `2.003 S_exposed` when t/c < 0.05.
pub fn surface_wetted_area(exposed_area: f64, thickness_ratio: f64) -> f64 {
    if thickness_ratio < 0.05 { 2.003 * exposed_area } else { exposed_area * (1.977 + 0.52 * thickness_ratio) }
}

/// Body wetted area from length and diameter (Torenbeek, "Synthesis of Subsonic Airplane
/// Design", app. F): `S_wet = pi d l (1 - 2/lambda)^(2/3) (1 + 1/lambda^2)`, lambda = l/d > 2.
pub fn body_wetted_area(length: f64, diameter: f64) -> f64 {
    let lambda = length / diameter;
    std::f64::consts::PI
        * diameter
        * length
        * (1.0 - 2.0 / lambda).max(0.0).powf(2.0 / 3.0)
        * (1.0 + 1.0 / (lambda * lambda))
}

/// Computes the build-up.
pub fn build_up(g: &Geometry) -> Breakdown {
    let air = us76(g.altitude_m, AltitudeKind::Geometric, 0.0);
    let nu = air.viscosity_pa_s / air.density_kg_m3;
    let mut lines = Vec::new();
    for c in &g.components {
        let n = f64::from(c.count);
        let (length, swet, ff, factors) = match c.shape {
            Shape::Surface { wetted_area_m2, mac_m, thickness_ratio, x_max_thickness, r_ls } => {
                (mac_m, wetted_area_m2, surface_form_factor(thickness_ratio, x_max_thickness), c.r_wf * r_ls)
            }
            Shape::Body { wetted_area_m2, length_m, max_diameter_m } => {
                (length_m, wetted_area_m2, body_form_factor(length_m / max_diameter_m), c.r_wf)
            }
        };
        let re = g.tas_mps * length / nu;
        let cf = c.friction.cf(re);
        let ratio = n * swet / g.reference_area_m2;
        lines.push(Line {
            name: c.name.clone(),
            count: c.count,
            reynolds: re,
            cf,
            form_factor: ff,
            factors,
            swet_over_sref: ratio,
            cd0: factors * cf * ff * ratio,
            friction: c.friction,
        });
    }
    let gear = f64::from(g.gear_legs) * g.gear_cd0_per_leg;
    let sum = lines.iter().map(|l| l.cd0).sum::<f64>() + gear;
    Breakdown {
        lines,
        gear_cd0: gear,
        sum,
        allowance: g.allowance,
        total: sum * g.allowance,
        kinematic_viscosity_m2_s: nu,
    }
}

impl fmt::Display for Breakdown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<18} {:>3} {:>11} {:>9} {:>7} {:>7} {:>10} {:>9} {:>6}",
            "component", "n", "Re", "Cf", "FF", "R", "Swet/Sref", "CD0", "share"
        )?;
        for l in &self.lines {
            writeln!(
                f,
                "{:<18} {:>3} {:>11.4e} {:>9.6} {:>7.4} {:>7.4} {:>10.4} {:>9.6} {:>5.1}%",
                l.name,
                l.count,
                l.reynolds,
                l.cf,
                l.form_factor,
                l.factors,
                l.swet_over_sref,
                l.cd0,
                100.0 * l.cd0 / self.sum
            )?;
        }
        if self.gear_cd0 > 0.0 {
            writeln!(
                f,
                "{:<18} {:>3} {:>58.6} {:>5.1}%",
                "landing gear",
                "",
                self.gear_cd0,
                100.0 * self.gear_cd0 / self.sum
            )?;
        }
        writeln!(f, "sum of components{:>61.6}", self.sum)?;
        write!(f, "CD0 (x {} allowance){:>57.6}", self.allowance, self.total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_laws() {
        assert!((Friction::Laminar.cf(1e6) - 1.328e-3).abs() < 1e-15);
        assert!((Friction::Turbulent.cf(1e6) - 0.455 / 6f64.powf(2.58)).abs() < 1e-15);
        // all laminar and all turbulent are the mixed law's limits
        assert!((Friction::Mixed { x_transition: 1.0 }.cf(2e6) - Friction::Laminar.cf(2e6)).abs() < 1e-15);
        assert!((Friction::Mixed { x_transition: 0.0 }.cf(2e6) - Friction::Turbulent.cf(2e6)).abs() < 1e-15);
        let m = Friction::Mixed { x_transition: 0.3 }.cf(2e6);
        assert!(m > Friction::Laminar.cf(2e6) && m < Friction::Turbulent.cf(2e6));
    }

    #[test]
    fn r_ls_fit_matches_the_figure_unswept() {
        assert!((r_ls_low_speed(0.0) - 1.0667).abs() < 1e-3);
        assert!(r_ls_low_speed(0.5) < r_ls_low_speed(0.0));
    }
}
