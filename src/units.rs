//! The only home of unit-conversion constants. Inside x2c everything is SI and radians; these
//! convert at the two edges (loading files, presenting results).

/// Metres per foot (exact, international foot).
pub const M_PER_FT: f64 = 0.3048;
/// Square metres per square foot.
pub const M2_PER_FT2: f64 = M_PER_FT * M_PER_FT;
/// Newtons per pound-force (exact: 0.45359237 kg x 9.80665 m/s^2).
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// Kilograms per slug (lbf s^2/ft).
pub const KG_PER_SLUG: f64 = N_PER_LBF / M_PER_FT;
/// kg m^2 per slug ft^2.
pub const KG_M2_PER_SLUG_FT2: f64 = KG_PER_SLUG * M2_PER_FT2;
/// Metres per second per knot (exact: 1852 m per nautical mile).
pub const MPS_PER_KT: f64 = 1852.0 / 3600.0;
/// Standard gravity \[m/s^2\] (exact; 32.174 ft/s^2 in the thesis).
pub const G0_MPS2: f64 = 9.806_65;
/// Pascals per lbf/ft^2.
pub const PA_PER_PSF: f64 = N_PER_LBF / M2_PER_FT2;
/// kg/m^3 per slug/ft^3.
pub const KG_M3_PER_SLUG_FT3: f64 = KG_PER_SLUG / (M_PER_FT * M_PER_FT * M_PER_FT);
/// Spring rate: N/m per lbf/ft.
pub const N_PER_M_PER_LBF_PER_FT: f64 = N_PER_LBF / M_PER_FT;

/// Metres per inch.
pub const M_PER_IN: f64 = 0.0254;

/// Watts per mechanical horsepower (550 ft lbf/s).
pub const W_PER_HP: f64 = 550.0 * M_PER_FT * N_PER_LBF;

/// Kilograms per pound (mass).
pub const KG_PER_LB: f64 = 0.453_592_37;
