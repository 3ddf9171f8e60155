//! The unsteady 2-D panel method with a free vortex wake.
//!
//! # Formulation: Dirichlet source–doublet panels with a Morino Kutta condition
//!
//! The flow is computed in the inertial frame with the fluid at rest at
//! infinity. The perturbation potential φ is represented by constant-strength
//! source (σ) and doublet (μ) panels on the body with the potential inside the
//! body set to zero (Green's third identity). Then σ = n·v_s is known from the
//! surface velocity v_s = Σ_j J_kj Q̇_j (no penetration of the moving, deforming
//! surface, with the Jacobian of [`crate::geometry::BodyGeometry`]), and the N
//! unknowns μ_i are the surface potential itself. The interior condition at the
//! N control points reads
//!
//! ```text
//! Σ_k D_ik μ_k + μ_w c_i = −Σ_k S_ik σ_k − w_i
//! ```
//!
//! with D, S the doublet and source influence of the panels (D_ii = −½), c_i the
//! influence of the element shed over the step, and w_i the potential of the
//! free wake. The shed element (Basu & Hancock's) is a straight uniform vortex
//! sheet from the trailing edge back along the path the trailing edge swept
//! over the step: a doublet panel falling linearly from μ_w at the trailing
//! edge to the total wake circulation at its far end. When the step is
//! committed its circulation becomes one point vortex at its midpoint. The free
//! wake is a chain of constant doublet panels through the point vortices
//! (newest first), each carrying the circulation of all the wake beyond it:
//! exactly the field of the point vortices with their branch cuts along the
//! wake, so the body potential does not jump when a vortex passes by.
//!
//! **Kutta condition** (Morino's linear one): μ_w = μ_upper − μ_lower at the two
//! trailing-edge panels (panel N−1 and panel 0). It is a rank-one change of D,
//! solved with the Sherman–Morrison formula on the one LU factorisation of D
//! that also gives the unit potentials.
//!
//! **Kelvin's theorem** holds exactly: the bound circulation is
//! Γ_b = μ_lower − μ_upper = −μ_w, the wake's total is μ_w, so the vortex shed
//! over a step is Γ_shed = μ_w − Γ_wake,old and Γ_b + Γ_wake = 0 to round-off.
//!
//! **Unit (Kirchhoff) potentials**: D φ_j = −S (n·J_j), without wake or
//! circulation (a closed doublet sheet carries no net circulation), on the same
//! factorisation. The added-mass matrix M_a,jk = −ρ ∮ φ_j (n·J_k) ds follows from
//! the kinetic energy T = −½ρ ∮ φ ∂φ/∂n ds; it is symmetrised and the asymmetry
//! before symmetrisation is reported.
//!
//! **Pressure** by unsteady Bernoulli for a point moving with the surface:
//! p/ρ = −(dφ/dt − v_s·∇φ) − ½|∇φ|², with ∇φ = (dμ/ds) t + σ n (dμ/ds by
//! three-point differences along the surface, one-sided at the trailing edge).
//! With φ = Σ_j Q̇_j φ_j + φ_c, dφ/dt = Σ_j Q̈_j φ_j + Σ_j Q̇_j dφ_j/dt + dφ_c/dt;
//! the last two are backward differences between steps (the history is kept in
//! [`Flow`]), the first is left to the caller: it is the added-mass force
//! −M_a Q̈, which the structure solves implicitly ([`FlowSolution::pressure`]
//! adds it back for given Q̈).
//!
//! **Wake**: shed vorticity becomes Krasny-blob point vortices convected by
//! Heun's second-order method (see [`FlowSolver::advance`]).
//!
//! **Near the body** ([`near_body`], [`FlowParams::near_body`]): with
//! [`NearBody::Reflect`] (the default) a vortex that the predictor or the
//! corrector puts inside the body is mirrored back out across the nearest
//! panel (at least a quarter core radius outside), its circulation kept, so
//! Kelvin's theorem stays exact; and where a panel of the doublet chain passes
//! through the body (a tail sweeping through its wake) the chain's potential
//! jump of μ at the control points is removed, i.e. the branch cut is taken
//! around the body, so the surface potential stays smooth and dφ/dt sees no
//! spurious ρμ/Δt. Both only ever act where the strict mode
//! ([`NearBody::Error`], which stops with [`HydroError::VortexInsideBody`])
//! would stop or see the jump: every other run is bit for bit the same. The
//! events are kept in the flow ([`Flow::near_body_events`]).
//!
//! **Ambient current** ([`FlowSolver::solve_in_current`]): a uniform current
//! U(t) in the inertial frame. φ is then the perturbation of the current, the
//! fluid velocity U + ∇φ. The body sees the relative flow, σ = n·(v_s − U);
//! the wake vortices, and the newborn one, move with U plus the induced
//! velocity; the shed element lies along the trailing edge's path through the
//! water. Kelvin's theorem is untouched (a uniform stream carries no
//! vorticity). The surface potential splits as μ = Σ_j Q̇_j φ_j + φ_U + φ_c,
//! φ_U = −U·(φ_X, φ_Y) the current's flow about the body (two more unit
//! problems on the same factorisation), and unsteady Bernoulli in the frame
//! of the water reads
//!
//! ```text
//! p/ρ = −a·(x − x̄) − dφ/dt + (v_s − U)·∇φ − ½|∇φ|²,   a = dU/dt,
//! ```
//!
//! the first term the ambient pressure that accelerates the water (gradient
//! −ρa; zero at the mean control point x̄). dφ_U/dt is a backward difference
//! like the rest of dφ/dt, a = (U − U_prev)/Δt the same one, so a step in the
//! current gives the impulse (ρA + M_a) ΔU of its Froude–Krylov and
//! added-mass force. In a steady current the solve is the still-water solve
//! seen from a frame moving with the water (Galilean invariance), which
//! `tests/hydro_current.rs` checks to round-off.
//!
//! # Why this formulation
//! - The unknown is the surface potential, which the pressure (∂φ/∂t) and the
//!   added mass both need: no integration of velocities along the surface, no
//!   reference potential, no branch-cut jumps when a vortex crosses the line of
//!   integration (the weak point of Basu & Hancock for a tail sweeping through
//!   its own wake).
//! - The Kutta condition is linear, so one factorisation serves the full
//!   problem and the nQ unit problems, and nothing is iterated.
//! - The seed (Galls & Rediniotis, section "Flow Solver") follows Basu &
//!   Hancock (sources + uniform vorticity + a shed element with the quadratic
//!   equal-pressure Kutta condition). Both enforce no penetration, Kelvin and a
//!   Kutta condition; they differ at second order in the unsteady Kutta
//!   condition, which the Theodorsen and Garrick tests bound.
//!
//! ## Reference
//! - Katz, J. & Plotkin, A., *Low-Speed Aerodynamics*, 2nd ed. (2001), §§11.2,
//!   13.1–13.8 (Dirichlet source–doublet method, unsteady wake).
//! - Morino, L. & Kuo, C.-C., "Subsonic potential aerodynamics for complex
//!   configurations: a general theory", AIAA J. 12(2) (1974) (the Kutta condition).
//! - Basu, B. C. & Hancock, G. J., J. Fluid Mech. 87 (1978) 159–178.
//! - Galls, S. F. & Rediniotis, O. K., AIAA J. 45(5) (2007), "Flow Solver".

mod amalgamation;
mod error;
mod flow;
mod influence;
mod loads;
mod lu;
pub mod near_body;
mod params;
mod solution;
mod solver;
pub mod treecode;
mod wake;

pub use amalgamation::{setting as amalgamation_setting, Amalgamation, BodyBox, DistanceFrom};
pub use error::HydroError;
pub use flow::{Flow, PointVortex};
pub use loads::{integrate_loads, integrate_loads_into, Loads};
pub use near_body::{NearBody, NearBodyEvent, NearBodyStage};
pub use params::FlowParams;
pub use solution::FlowSolution;
pub use solver::{FlowSolver, MIN_PANELS};
pub use treecode::{TreecodeParams, WakeSummation};
