//! The time history every training case records, and the run that makes it.

use serde::{Deserialize, Serialize};

use crate::coupling::{Outputs, SimConfig, Simulation, SpineCommand};

/// Per-step history of one case (the initial state first), SI units and rad.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct History {
    /// Time, s.
    pub t: Vec<f64>,
    /// Centre of mass, m.
    pub x: Vec<f64>,
    /// Centre of mass, m.
    pub y: Vec<f64>,
    /// Heading (body pitch), rad, unwrapped.
    pub theta: Vec<f64>,
    /// Direction of the centre-of-mass velocity, rad, unwrapped.
    pub course: Vec<f64>,
    /// Speed of the centre of mass, m/s.
    pub speed: Vec<f64>,
    /// Tail-root deflection θ_TEroot, rad.
    pub tail_root: Vec<f64>,
    /// Joint-6 actuator torque, N·m.
    pub torque6: Vec<f64>,
}

impl History {
    fn push(&mut self, o: &Outputs) {
        let course = o.theta + o.v.atan2(o.u);
        let unwrap = |prev: Option<&f64>, a: f64| match prev {
            Some(p) => p + wrap(a - p),
            None => a,
        };
        self.theta.push(unwrap(self.theta.last(), o.theta));
        self.course.push(unwrap(self.course.last(), course));
        self.t.push(o.t);
        self.x.push(o.x);
        self.y.push(o.y);
        self.speed.push(o.speed);
        self.tail_root.push(o.tail_root);
        self.torque6.push(o.joint_torques[5]);
    }

    /// The index of the sample nearest to `t`, if the history reaches it.
    pub fn index_at(&self, t: f64) -> Option<usize> {
        let dt = self.t.get(1)? - self.t[0];
        let i = ((t - self.t[0]) / dt).round();
        (i >= 0.0 && (i as usize) < self.t.len()).then_some(i as usize)
    }
}

/// `a` wrapped to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let w = a - two_pi * (a / two_pi).round();
    if w <= -std::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}

/// Runs `config` for `duration` s with the timed `commands` (time order) and
/// returns the history and, if the simulation failed, why (the history then
/// ends there).
pub fn run(
    config: SimConfig,
    commands: &[(f64, SpineCommand)],
    duration: f64,
) -> (History, Option<String>) {
    let mut history = History::default();
    let mut sim = match Simulation::new(config) {
        Ok(sim) => sim,
        Err(e) => return (history, Some(e.to_string())),
    };
    let steps = (duration / sim.dt()).round() as u64;
    let mut next = 0;
    history.push(sim.outputs());
    for _ in 0..steps {
        while next < commands.len() && commands[next].0 <= sim.time() + 1e-9 {
            if let Err(e) = sim.command(commands[next].1.clone()) {
                return (history, Some(e.to_string()));
            }
            next += 1;
        }
        if let Err(e) = sim.step() {
            return (history, Some(e.to_string()));
        }
        history.push(sim.outputs());
    }
    (history, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_maps_into_the_half_open_interval() {
        use std::f64::consts::PI;
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-PI) - PI).abs() < 1e-12);
        assert!((wrap(0.5 + 4.0 * PI) - 0.5).abs() < 1e-12);
    }
}
