//! The vehicle description: link chain, base body, link mass properties, tail
//! springs and dampers. Immutable data; the solvers live in `dynamics`.

use std::path::Path;

use nalgebra::{DVector, Vector2};
use serde::{Deserialize, Serialize};

use super::distribution::scaled_distribution;
use super::link::{BaseBody, Link};
use super::BodyError;
use crate::buffer::zeroed;
use crate::check::{self, InvalidParameter};
use crate::dynamics::{Joint, JointKind, PlanarModel, RigidBody};
use crate::geometry::{LinkChain, N_ACTUATED, N_BASE};

/// Default torsional stiffness of every tail joint, N·m/rad.
///
/// Chosen for a first tail mode in water of 0.98 Hz with the body and spine held
/// (see [`crate::body::tail_modes_in_water`]: structural mass 0.48 kg over the tail,
/// thin-plate added mass of the whole 1 m chord with ρ = 1000 kg/m³ and span
/// 0.1217 m, about 60 times the structure's). The seed's maneuvers command the tail
/// root in ramps of ΔT = 0.5–1.5 s and C-start quarters of 0.5 s: a tail with a
/// 1 s natural period lags and overshoots such ramps visibly and then rings, as
/// the seed's joint-6 torques do after each turn, without the resonance a softer
/// tail would meet at the 1.5–2 Hz of cruise tail beats (Strouhal 0.3, 1.14 m/s,
/// amplitude 0.2 c). In vacuum the same tail would ring at 7.8 Hz.
pub const DEFAULT_TAIL_STIFFNESS: f64 = 80.0;
/// Default torsional damping of every tail joint, N·m·s/rad: a structural damping
/// ratio of 0.10 in the first mode in water, so a free tail oscillation decays
/// with a time constant of 1.6 s, as the seed's "oscillations last only a few
/// seconds"; the wake adds its own damping. Higher modes are overdamped
/// (uniform joint dampers act like stiffness-proportional damping).
pub const DEFAULT_TAIL_DAMPING: f64 = 2.6;

/// The articulated vehicle. `links[i]` is link i+1 of the chain (`chain.lengths[i]`);
/// links 1–6 are actuated, the rest the passive tail, whose joints 7…n carry the
/// springs `tail_stiffness` and dampers `tail_damping` (rest angle 0):
/// `τ_i = −K_i q_i − D_i q̇_i`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "VehicleSpec", into = "VehicleSpec")]
pub struct Vehicle {
    /// Link lengths of the camber line, nose first.
    pub chain: LinkChain,
    /// The base body (payload and ballast) hinged to the head link.
    pub base: BaseBody,
    /// Mass properties of each link, nose first.
    pub links: Vec<Link>,
    /// N·m/rad, one per tail joint.
    pub tail_stiffness: Vec<f64>,
    /// N·m·s/rad, one per tail joint.
    pub tail_damping: Vec<f64>,
}

/// The file form of a [`Vehicle`] (TOML or JSON). Unknown fields are an error.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// The base body.
    pub base: BaseBody,
    /// The links, nose first; their lengths make the chain.
    pub links: Vec<Link>,
    /// N·m/rad, one per tail joint.
    pub tail_stiffness: Vec<f64>,
    /// N·m·s/rad, one per tail joint.
    pub tail_damping: Vec<f64>,
}

impl TryFrom<VehicleSpec> for Vehicle {
    type Error = BodyError;
    fn try_from(spec: VehicleSpec) -> Result<Self, BodyError> {
        Vehicle::from_spec(spec)
    }
}

impl From<Vehicle> for VehicleSpec {
    fn from(v: Vehicle) -> Self {
        VehicleSpec {
            base: v.base,
            links: v.links,
            tail_stiffness: v.tail_stiffness,
            tail_damping: v.tail_damping,
        }
    }
}

impl Default for Vehicle {
    /// The seed's vehicle: 10 kg, 0.5 kg·m² about the centre of mass at 12 %
    /// of a 1 m chord; mass shares as in [`crate::body::distribution`].
    fn default() -> Self {
        Vehicle::from_totals(
            10.0,
            0.5,
            0.12,
            1.0,
            DEFAULT_TAIL_STIFFNESS,
            DEFAULT_TAIL_DAMPING,
        )
        .expect("the default vehicle is valid")
    }
}

impl Vehicle {
    /// The default chain (6 × 0.1 c body, 10 × 0.04 c tail) scaled to `chord`,
    /// the default mass shares scaled to these totals, uniform tail springs and
    /// dampers. Fails, naming the parameter, when the totals cannot be met.
    pub fn from_totals(
        mass: f64,
        inertia: f64,
        com_fraction: f64,
        chord: f64,
        tail_stiffness: f64,
        tail_damping: f64,
    ) -> Result<Vehicle, BodyError> {
        check::positive("chord", chord)?;
        let chain = LinkChain::uniform(chord, 0.6, N_ACTUATED, 10)
            .map_err(|e| InvalidParameter::new("chord", chord, e.to_string()))?;
        let (base, links) = scaled_distribution(&chain, mass, inertia, com_fraction)?;
        let n_tail = chain.n_links() - N_ACTUATED;
        Vehicle::from_spec(VehicleSpec {
            base,
            links,
            tail_stiffness: vec![tail_stiffness; n_tail],
            tail_damping: vec![tail_damping; n_tail],
        })
    }

    /// Builds and validates a vehicle from its file form.
    pub fn from_spec(spec: VehicleSpec) -> Result<Vehicle, BodyError> {
        spec.base.validate()?;
        if spec.links.len() <= N_ACTUATED {
            return Err(InvalidParameter::new(
                "links",
                format_args!("{} links", spec.links.len()),
                format!("need more than {N_ACTUATED} (the actuated spine)"),
            )
            .into());
        }
        for (i, l) in spec.links.iter().enumerate() {
            l.validate(i)?;
        }
        let n_tail = spec.links.len() - N_ACTUATED;
        for (name, v) in [
            ("tail_stiffness", &spec.tail_stiffness),
            ("tail_damping", &spec.tail_damping),
        ] {
            if v.len() != n_tail {
                return Err(InvalidParameter::new(
                    name,
                    format_args!("{} values", v.len()),
                    format!("need one per tail joint ({n_tail})"),
                )
                .into());
            }
            for (i, &x) in v.iter().enumerate() {
                check::non_negative(format!("{name}[{i}]"), x)?;
            }
        }
        let chain = LinkChain::from_lengths(spec.links.iter().map(|l| l.length).collect())
            .map_err(|e| InvalidParameter::new("links.length", "", e.to_string()))?;
        Ok(Vehicle {
            chain,
            base: spec.base,
            links: spec.links,
            tail_stiffness: spec.tail_stiffness,
            tail_damping: spec.tail_damping,
        })
    }

    /// Reads a vehicle from a `.toml` or `.json` file, validated.
    pub fn load(path: &Path) -> Result<Vehicle, BodyError> {
        let file_error = |message: String| BodyError::File {
            path: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| file_error(e.to_string()))?;
        let spec: VehicleSpec = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => toml::from_str(&text).map_err(|e| file_error(e.to_string()))?,
            Some("json") => serde_json::from_str(&text).map_err(|e| file_error(e.to_string()))?,
            _ => return Err(file_error("expected a .toml or .json file".into())),
        };
        Vehicle::from_spec(spec).map_err(|e| file_error(e.to_string()))
    }

    /// Length of `Q`: 3 base coordinates + one per link.
    pub fn n_coords(&self) -> usize {
        N_BASE + self.links.len()
    }

    /// Number of links (actuated and tail).
    pub fn n_links(&self) -> usize {
        self.links.len()
    }

    /// Indices in `Q` of the actuated joints q1…q6.
    pub fn actuated_coords(&self) -> std::ops::Range<usize> {
        N_BASE..N_BASE + N_ACTUATED
    }

    /// Indices in `Q` of the passive tail joints q7…qn.
    pub fn tail_coords(&self) -> std::ops::Range<usize> {
        N_BASE + N_ACTUATED..self.n_coords()
    }

    /// Index of link `i` (0-based, nose first) among the bodies of [`Vehicle::model`].
    pub fn link_body(&self, i: usize) -> usize {
        N_BASE + i
    }

    /// Total mass, kg: base body plus links.
    pub fn total_mass(&self) -> f64 {
        self.base.mass + self.links.iter().map(|l| l.mass).sum::<f64>()
    }

    /// The floating-base multibody model: joints `x0, y0` (prismatic, massless
    /// frames), `θ` (revolute, carrying the base body), then one revolute joint
    /// per link. No gravity: the vehicle is neutrally buoyant.
    pub fn model(&self) -> PlanarModel {
        let mut joints = vec![
            Joint {
                kind: JointKind::PrismaticX,
                offset: Vector2::zeros(),
                body: RigidBody::MASSLESS,
            },
            Joint {
                kind: JointKind::PrismaticY,
                offset: Vector2::zeros(),
                body: RigidBody::MASSLESS,
            },
            Joint {
                kind: JointKind::Revolute,
                offset: Vector2::zeros(),
                body: RigidBody {
                    mass: self.base.mass,
                    com: self.base.com,
                    inertia: self.base.inertia,
                },
            },
        ];
        let mut previous_length = 0.0;
        for l in &self.links {
            joints.push(Joint {
                kind: JointKind::Revolute,
                offset: Vector2::new(previous_length, 0.0),
                body: RigidBody {
                    mass: l.mass,
                    com: Vector2::new(l.com, 0.0),
                    inertia: l.inertia,
                },
            });
            previous_length = l.length;
        }
        PlanarModel {
            joints,
            root_origin: Vector2::zeros(),
            root_angle: 0.0,
            gravity: Vector2::zeros(),
        }
    }

    /// World centres of mass of the links, nose first.
    pub fn link_com_positions(&self, q: &[f64]) -> Vec<Vector2<f64>> {
        self.link_coms(q).map(|(_, c)| c).collect()
    }

    /// [`Vehicle::link_com_positions`] into `out`, reusing its storage.
    pub fn link_com_positions_into(&self, q: &[f64], out: &mut Vec<Vector2<f64>>) {
        out.clear();
        out.extend(self.link_coms(q).map(|(_, c)| c));
    }

    /// Each link with its world centre of mass, nose first, without
    /// collecting the joint points and angles: the same operations as
    /// [`LinkChain::joint_points`] and [`LinkChain::link_angles`] in the
    /// same order, so the same bits.
    fn link_coms<'a>(
        &'a self,
        q: &'a [f64],
    ) -> impl Iterator<Item = (&'a Link, Vector2<f64>)> + 'a {
        assert_eq!(q.len(), self.chain.n_coords(), "Q has the wrong length");
        let mut angle = q[2];
        let mut p = Vector2::new(q[0], q[1]);
        let steps = self.chain.lengths.iter().zip(&q[N_BASE..]);
        self.links.iter().zip(steps).map(move |(l, (length, qi))| {
            angle += qi;
            let e = Vector2::new(angle.cos(), angle.sin());
            let c = p + l.com * e;
            p += *length * e;
            (l, c)
        })
    }

    /// World centre of mass of the base body.
    pub fn base_com_position(&self, q: &[f64]) -> Vector2<f64> {
        let (s, c) = q[2].sin_cos();
        let b = self.base.com;
        Vector2::new(q[0] + c * b.x - s * b.y, q[1] + s * b.x + c * b.y)
    }

    /// Centre of mass of the whole vehicle (the seed's Eqs. 6–7, base body included).
    pub fn centre_of_mass(&self, q: &[f64]) -> Vector2<f64> {
        let mut first = self.base.mass * self.base_com_position(q);
        for (l, c) in self.link_coms(q) {
            first += l.mass * c;
        }
        first / self.total_mass()
    }

    /// Velocity of the centre of mass, Σ m_i v_i / M, from the chain's
    /// kinematics: the base body's centre moves with the nose plus θ̇ × its
    /// offset, and each link's centre with its joint plus θ̇_i × its offset
    /// (θ̇_i = Q̇[2] + q̇1 + … + q̇i).
    pub fn com_velocity(&self, q: &[f64], qd: &[f64]) -> Vector2<f64> {
        let angles = self.chain.link_angles(q);
        let rates = self.chain.link_angles(qd);
        // d/dt of r(θ) = R(θ) r₀ is θ̇ ẑ × r.
        let swing = |r: Vector2<f64>, w: f64| w * Vector2::new(-r.y, r.x);
        let nose = Vector2::new(qd[0], qd[1]);
        let (s, c) = q[2].sin_cos();
        let b = self.base.com;
        let base = Vector2::new(c * b.x - s * b.y, s * b.x + c * b.y);
        let mut p = self.base.mass * (nose + swing(base, qd[2]));
        let mut joint = nose;
        for (l, (a, w)) in self.links.iter().zip(angles.iter().zip(&rates)) {
            let e = Vector2::new(a.cos(), a.sin());
            p += l.mass * (joint + swing(l.com * e, *w));
            joint += swing(l.length * e, *w);
        }
        p / self.total_mass()
    }

    /// Yaw inertia about the centre of mass in configuration `q`.
    pub fn inertia_about_com(&self, q: &[f64]) -> f64 {
        let c = self.centre_of_mass(q);
        let mut i =
            self.base.inertia + self.base.mass * (self.base_com_position(q) - c).norm_squared();
        for (l, p) in self.links.iter().zip(self.link_com_positions(q)) {
            i += l.inertia + l.mass * (p - c).norm_squared();
        }
        i
    }

    /// The tail springs `K_i` on the tail rows of a `Q`-length vector, zero elsewhere
    /// (for [`crate::dynamics::Implicit::apply`]).
    pub fn stiffness_diagonal(&self) -> DVector<f64> {
        self.tail_diagonal(&self.tail_stiffness)
    }

    /// The tail dampers `D_i` on the tail rows of a `Q`-length vector, zero elsewhere.
    pub fn damping_diagonal(&self) -> DVector<f64> {
        self.tail_diagonal(&self.tail_damping)
    }

    /// [`Vehicle::stiffness_diagonal`] into `d` (resized), reusing its storage.
    pub fn stiffness_diagonal_into(&self, d: &mut DVector<f64>) {
        self.tail_diagonal_into(&self.tail_stiffness, d);
    }

    /// [`Vehicle::damping_diagonal`] into `d` (resized), reusing its storage.
    pub fn damping_diagonal_into(&self, d: &mut DVector<f64>) {
        self.tail_diagonal_into(&self.tail_damping, d);
    }

    fn tail_diagonal(&self, values: &[f64]) -> DVector<f64> {
        let mut d = DVector::zeros(self.n_coords());
        self.tail_diagonal_into(values, &mut d);
        d
    }

    fn tail_diagonal_into(&self, values: &[f64], d: &mut DVector<f64>) {
        zeroed(d, self.n_coords());
        for (k, i) in self.tail_coords().enumerate() {
            d[i] = values[k];
        }
    }

    /// Spring and damper generalised forces of the tail, `τ_i = −K_i q_i − D_i q̇_i`
    /// on the tail rows, zero elsewhere.
    pub fn passive_torques(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        let mut tau = DVector::zeros(self.n_coords());
        self.passive_torques_into(q, qd, &mut tau);
        tau
    }

    /// [`Vehicle::passive_torques`] into `tau` (resized), reusing its storage.
    pub fn passive_torques_into(&self, q: &[f64], qd: &[f64], tau: &mut DVector<f64>) {
        zeroed(tau, self.n_coords());
        for (k, i) in self.tail_coords().enumerate() {
            tau[i] = -self.tail_stiffness[k] * q[i] - self.tail_damping[k] * qd[i];
        }
    }
}
