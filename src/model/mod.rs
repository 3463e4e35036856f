//! Case file → validated [`Case`] → the matrices of the equations of motion (SPEC §1).
//!
//! Coordinates `q = [u_x, u_y, u_z, r_x, r_y, r_z, s_1 … s_S]` (body translation of G, small
//! rotations, then one absolute displacement per absorber mass along its axis). A body point at
//! `r` moves `d(r) = B(r) q_body`, `B(r) = [I₃, −[r]×]`.
//!
//! * Mass: `M_body = [[M0 I, −M0[c]×], [M0[c]×, J_c + M0 [c]×ᵀ[c]×]]`, plus for each absorber
//!   mass `m` at `p` with axis `n`: `m` on its own coordinate and `m B(p)ᵀ (I − n nᵀ) B(p)` on
//!   the body block (it is carried across its axis).
//! * Elements: elongation `Δ_e = b_eᵀ q`; supports `b = [B(a)ᵀ n; 0]`, torsion `b = e_{3+i}`,
//!   absorber stage 1 `Δ = nᵀB(p) q_body − s_1`, stage k `Δ = s_{k−1} − s_k`.
//! * `K_m = Σ_{e∈m} c0_e b_e b_eᵀ` (hereditary materials), `K = Σ_e c0_e b_e b_eᵀ`,
//!   `C = Σ_e d_e b_e b_eᵀ`, so that
//!   `M q̈ + C q̇ + K q − Σ_m K_m ∫₀ᵗ R_m(t−τ) q(τ) dτ = f(t)`.
//! * Loads: a force `F` at `r` enters as `f = [B(r)ᵀ F; 0]`.
//! * Reduction: `[body] dofs` keeps the listed body coordinates (and every absorber
//!   coordinate); the others are held at zero, i.e. rows and columns are deleted.

mod absorber;
mod assembly;
mod base;
pub mod base_signal;
mod cache;
mod conditioning;
mod diagnostics;
pub(crate) mod error;
mod programme;
mod schema;
mod stiffness;
mod types;
mod validate;

use nalgebra::{Matrix3, Vector3};

pub use absorber::tuned_stiffness;
pub use assembly::{
    AbsorberLabel, Coordinate, Element, ElementKind, HereditaryStiffness, Load, LoadShape, Model,
    Observer,
};
pub(crate) use base::foundation_term;
pub use base::{BaseLoad, BaseMotion, BaseSignal, HarmonicRate};
pub use diagnostics::{nearest, one_of};
pub use error::{CaseError, Diagnostic, Location};
pub use programme::{ProfileError, Rotor, Segment, SegmentKind, SpeedProfile};
pub use types::{
    default_reference, Absorber, AbsorberStage, Axis, Body, Case, Evaluation, Force, ForceKind,
    GridError, LevelReference, Material, ObservePoint, ResponseGrid, StageTuning, StiffnessForm,
    Support, Torsion, BODY_DOFS,
};
pub(crate) use validate::record_error;

/// `[r]×`, the cross-product matrix: `[r]× v = r × v`.
pub fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// `B(r) = [I₃, −[r]×]` (3×6): displacement of the body point `r` from the body coordinates.
pub fn point_map(r: &Vector3<f64>) -> nalgebra::Matrix3x6<f64> {
    let mut b = nalgebra::Matrix3x6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    b.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(r)));
    b
}

#[cfg(test)]
mod tests;
