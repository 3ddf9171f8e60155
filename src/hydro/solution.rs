//! The flow about the body at one instant, with its unit potentials and the
//! pressure split for implicit added-mass coupling.

use nalgebra::{DMatrix, DVector, Vector2};

/// The result of [`super::FlowSolver::solve`]: surface potentials, velocities
/// and pressures at the control points, the added-mass matrix and the shed vortex.
#[derive(Clone, Debug)]
pub struct FlowSolution {
    /// nQ × nQ added-mass matrix per unit span, M_a,jk = −ρ ∮ φ_j (n·∂x/∂Q_k) ds
    /// (n out of the body), symmetrised. Symmetric positive semi-definite
    /// (definite for independent modes); for the vehicle the θ and q1 columns
    /// coincide, so it is only semi-definite there.
    pub added_mass: DMatrix<f64>,
    /// N × nQ unit (Kirchhoff) potentials φ_j at the control points.
    pub unit_potentials: DMatrix<f64>,
    /// Pressure at each control point (gauge, p∞ = 0) with the Σ_j Q̈_j φ_j part
    /// of ∂φ/∂t left out.
    pub pressure_rest: Vec<f64>,
    /// Generalised load (nQ, per unit span) of `pressure_rest`:
    /// F_j = −Σ_k p_k l_k (n_k · J_kj).
    pub load_rest: DVector<f64>,
    /// Bound circulation Γ_b (counter-clockwise positive; negative for a foil
    /// lifting upwards while flying towards −x).
    pub gamma_bound: f64,
    /// Total perturbation potential φ at the control points.
    pub potential: Vec<f64>,
    /// Circulatory part φ − Σ_j Q̇_j φ_j − φ_U at the control points (φ_U the
    /// potential of the ambient current about the body, zero in still water).
    pub circulatory_potential: Vec<f64>,
    /// Source strengths σ = n·v_s (the normal velocity of the surface).
    pub source_strength: Vec<f64>,
    /// Velocity of each control point, v_s = Σ_j J_kj Q̇_j.
    pub surface_velocity: Vec<Vector2<f64>>,
    /// Perturbation velocity ∇φ at each control point (inertial frame); the
    /// fluid moves with `current` + ∇φ.
    pub fluid_velocity: Vec<Vector2<f64>>,
    /// Circulation of the vortex shed over this step (0 for a steady solution).
    pub shed_gamma: f64,
    /// Where the shed vortex is born.
    pub shed_position: Vector2<f64>,
    /// Strength of the wake doublet at the trailing edge, μ_upper − μ_lower = −Γ_b.
    pub wake_doublet: f64,
    /// ‖M − Mᵀ‖_F / ‖M‖_F of the added-mass matrix before symmetrisation: a
    /// measure of the discretisation error.
    pub added_mass_asymmetry: f64,
    /// The uniform ambient current the flow was solved in, m/s (inertial
    /// frame; zero in still water).
    pub current: Vector2<f64>,
    /// The current's potential about the body, −U·(φ_X, φ_Y), at the control points.
    pub(crate) current_potential: Vec<f64>,
    pub(crate) density: f64,
    pub(crate) dt: f64,
    pub(crate) n_wake: usize,
    pub(crate) steady: bool,
}

/// The empty solution (no panels), a buffer for
/// [`super::FlowSolver::solve_in_current_into`] to fill.
impl Default for FlowSolution {
    fn default() -> Self {
        Self {
            added_mass: DMatrix::zeros(0, 0),
            unit_potentials: DMatrix::zeros(0, 0),
            pressure_rest: Vec::new(),
            load_rest: DVector::zeros(0),
            gamma_bound: 0.0,
            potential: Vec::new(),
            circulatory_potential: Vec::new(),
            source_strength: Vec::new(),
            surface_velocity: Vec::new(),
            fluid_velocity: Vec::new(),
            shed_gamma: 0.0,
            shed_position: Vector2::zeros(),
            wake_doublet: 0.0,
            added_mass_asymmetry: 0.0,
            current: Vector2::zeros(),
            current_potential: Vec::new(),
            density: 0.0,
            dt: 0.0,
            n_wake: 0,
            steady: false,
        }
    }
}

impl FlowSolution {
    /// Full pressure for generalised accelerations `qddot`:
    /// p = p_rest − ρ Σ_j Q̈_j φ_j.
    ///
    /// # Panics
    /// If `qddot.len()` differs from the number of generalised coordinates.
    pub fn pressure(&self, qddot: &[f64]) -> Vec<f64> {
        let mut p = Vec::new();
        self.pressure_into(qddot, &mut p);
        p
    }

    /// [`FlowSolution::pressure`] into `out`, reusing its storage.
    ///
    /// # Panics
    /// As [`FlowSolution::pressure`].
    pub fn pressure_into(&self, qddot: &[f64], out: &mut Vec<f64>) {
        assert_eq!(
            qddot.len(),
            self.unit_potentials.ncols(),
            "qddot must have one entry per generalised coordinate"
        );
        out.clear();
        out.extend(self.pressure_rest.iter().enumerate().map(|(i, p)| {
            let acc: f64 = qddot
                .iter()
                .enumerate()
                .map(|(j, a)| a * self.unit_potentials[(i, j)])
                .sum();
            p - self.density * acc
        }));
    }

    /// Whether this is a steady solution (which cannot be committed to a wake).
    pub fn is_steady(&self) -> bool {
        self.steady
    }

    /// Kutta–Joukowski force per unit span on a body with the bound
    /// circulation Γ_b moving with `velocity` through still fluid: in the body's
    /// frame the stream is U = −V and F = ρ Γ_b (U × ẑ) = ρ Γ_b (U_y, −U_x).
    pub fn kutta_joukowski_force(&self, velocity: Vector2<f64>) -> Vector2<f64> {
        let u = -velocity;
        self.density * self.gamma_bound * Vector2::new(u.y, -u.x)
    }
}
