//! Customised recursive Newton–Euler: τ, c = C q̇, g, M, their derivatives and the
//! regressor as nested straight-line programs in the dynamic coefficients a, instead
//! of evaluating the expanded closed forms.
//!
//! Every quantity of the recursion is *graded* (`graded`): X = Σ_ν ν X_ν, with ν a
//! monomial in the model's parameters (lengths, masses, centres of mass, inertias, g₀)
//! and X_ν a node of a hash-consed expression graph (`graph`) over s_i, c_i, q_i,
//! q̇_i, q̈_i in which symbolic zeros, ones and constants are folded away.
//!
//! The generated code takes a, not the parameters. Each a_k = Σ_ν A_kν ν; Gauss–Jordan
//! over ℚ picks K pivot monomials P with A_P invertible, low-degree monomials first
//! (`pivots`). The linear functional L(ν) = (A_P⁻¹ a)_ν on P, 0 elsewhere, maps
//! every a_k-polynomial to a_k, so τ_j(a) = L(τ_j): since τ_j = Σ_k Y_jk a_k,
//! L(τ_j) = Σ_k Y_jk L(a_k).
//!
//! L is linear, so it is pushed into the backward pass (`backward`) instead of
//! applied at the end: with L_λ(X) = L(λX) for a monomial shift λ (`engine`), a
//! link's wrench under L_λ is an ordinary Newton–Euler link wrench with "effective
//! parameters" L(λν). In standard DH, with moments about the joint, in link frame i,
//! r_i = (a_i, d_i sin α_i, d_i cos α_i):
//!
//! f^λ_i = L_λ(F_i) + R_{i+1} f^λ_{i+1},
//! n^λ_i = L_λ(N_i + c_i × F_i) + R_{i+1} n^λ_{i+1} + Σ_ρ r_{i,ρ} × f^{λρ}_i,
//! τ_i = (Rᵀz) · n¹_i (revolute) or (Rᵀz) · f¹_i (prismatic),
//!
//! where F_i = m_i v̇_ci and N_i = I_ci ω̇_i + ω_i × I_ci ω_i come from the textbook
//! forward pass of ω, ω̇, v̇ (`forward`, with the joint transforms of `transform`).
//! Shifts λ that divide no pivot contribute nothing and are cut. M may instead come
//! from composite rigid bodies under the same L (`composite`); M and C are also
//! derivatives of τ, and ∂τ/∂(q, q̇), ∂g/∂q derivatives of the graph
//! (`differentiate`).
//!
//! Each function is built under every variant (pivot order, orientation of
//! differences) and in every form (as built, with common factors taken out of its
//! sums, with its sums reassociated: `factor`, `reassociate`), and the smallest
//! program is kept (`variants`), then lowered to instructions (`lower`) in the
//! emission order that spills least (`schedule`). The entry points are in `programs`.

mod backward;
mod composite;
mod differentiate;
mod engine;
mod factor;
mod forward;
mod graded;
mod graph;
mod hash;
mod lower;
mod pivots;
mod programs;
mod reassociate;
mod schedule;
mod transform;
mod variants;

#[cfg(test)]
mod tests;

pub use composite::{forward_program, mass_program};
pub use programs::{
    derivatives_program, gravity_derivative_program, matrix_program, program, regressor_program,
    Terms,
};
