//! Reference maneuvers for comparing solver settings: the CLI's cruise, turn
//! and fast start with their default parameters, and the deviation of one run
//! from another (force and moment histories, final pose).

use super::{CouplingError, Outputs, SimConfig, Simulation, SpineCommand};

/// A reference maneuver (the defaults of `biofish maneuver`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Maneuver {
    /// Coasting from 1.14 m/s with the spine straight and the tail passive.
    Cruise,
    /// Tail root ramped to 30° over 1 s from 1.14 m/s: a steady clockwise turn.
    Turn,
    /// The seed's fast start from 0.11 m/s: θmax = 80°, ΔTa = 2 s from t = 0.25 s.
    FastStart,
}

impl Maneuver {
    /// The maneuver's configuration on top of `base` (its initial speed).
    pub fn config(self, base: SimConfig) -> SimConfig {
        SimConfig {
            initial_speed: match self {
                Self::Cruise | Self::Turn => 1.14,
                Self::FastStart => 0.11,
            },
            ..base
        }
    }

    /// Timed spine commands, in time order.
    pub fn commands(self) -> Vec<(f64, SpineCommand)> {
        match self {
            Self::Cruise => vec![],
            Self::Turn => vec![(
                0.0,
                SpineCommand::TailRoot {
                    angle: 30f64.to_radians(),
                    ramp_time: 1.0,
                },
            )],
            Self::FastStart => vec![(
                0.25,
                SpineCommand::CStart {
                    theta_max: 80f64.to_radians(),
                    duration: 2.0,
                },
            )],
        }
    }

    /// Runs the maneuver for `duration` s and returns the outputs at every step
    /// (the initial state first).
    pub fn run(self, base: SimConfig, duration: f64) -> Result<Vec<Outputs>, CouplingError> {
        let mut sim = Simulation::new(self.config(base))?;
        let mut schedule = self.commands();
        let steps = (duration / sim.dt()).round() as u64;
        let mut history = vec![sim.outputs().clone()];
        for _ in 0..steps {
            while schedule
                .first()
                .is_some_and(|(t, _)| *t <= sim.time() + 1e-9)
            {
                sim.command(schedule.remove(0).1)?;
            }
            sim.step()?;
            history.push(sim.outputs().clone());
        }
        Ok(history)
    }
}

/// How far a run strays from a reference run of the same maneuver and step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deviation {
    /// sqrt(Σ|F − F_ref|² / Σ|F_ref|²) over the force history (x and y).
    pub force: f64,
    /// sqrt(Σ(M − M_ref)² / ΣM_ref²) over the moment history.
    pub moment: f64,
    /// Distance between the final centres of mass, m.
    pub position: f64,
    /// Difference of the final headings, rad.
    pub heading: f64,
}

impl Deviation {
    /// Compares two histories sample by sample (the shorter one's length).
    pub fn between(run: &[Outputs], reference: &[Outputs]) -> Self {
        let (mut ef, mut rf, mut em, mut rm) = (0.0, 0.0, 0.0, 0.0);
        for (a, b) in run.iter().zip(reference) {
            ef += (a.force_x - b.force_x).powi(2) + (a.force_y - b.force_y).powi(2);
            rf += b.force_x.powi(2) + b.force_y.powi(2);
            em += (a.moment - b.moment).powi(2);
            rm += b.moment.powi(2);
        }
        let n = run.len().min(reference.len());
        let (a, b) = (&run[n - 1], &reference[n - 1]);
        Self {
            force: (ef / rf).sqrt(),
            moment: (em / rm).sqrt(),
            position: (a.x - b.x).hypot(a.y - b.y),
            heading: (a.theta - b.theta).abs(),
        }
    }
}
