//! Invariants of the coupled run: mirror symmetry, bit-identical reruns and
//! state restores, and (a bookkeeping check) zero total circulation to round-off.
//!
//! Kelvin's theorem holds by construction of the shed vortex (docs/references.md,
//! "Kelvin's theorem"), so its test checks that the coupled loop's wake
//! bookkeeping loses nothing, not the physics.

use biofish::coupling::{Outputs, SimConfig, Simulation, SpineCommand};

/// A short, coarse C-start: cheap, but every part of the loop works hard.
fn cstart_config() -> SimConfig {
    SimConfig {
        dt: 0.01,
        initial_speed: 0.5,
        ..SimConfig::default()
    }
}

fn run(config: SimConfig, commands: &[(f64, SpineCommand)], duration: f64) -> Vec<Outputs> {
    let mut sim = Simulation::new(config).unwrap();
    let mut out = vec![sim.outputs().clone()];
    let mut pending = commands.to_vec();
    while sim.time() < duration - 1e-9 {
        while let Some((t, _)) = pending.first() {
            if *t > sim.time() + 1e-9 {
                break;
            }
            sim.command(pending.remove(0).1).unwrap();
        }
        sim.step().unwrap();
        out.push(sim.outputs().clone());
    }
    out
}

fn cstart(theta_max: f64) -> Vec<(f64, SpineCommand)> {
    vec![(
        0.1,
        SpineCommand::CStart {
            theta_max,
            duration: 1.0,
        },
    )]
}

#[test]
fn bookkeeping_total_circulation_stays_zero_to_round_off_during_a_c_start() {
    let out = run(cstart_config(), &cstart(1.2), 1.2);
    let mut sim = Simulation::new(cstart_config()).unwrap();
    sim.command(SpineCommand::CStart {
        theta_max: 1.2,
        duration: 1.0,
    })
    .unwrap();
    for _ in 0..60 {
        sim.step().unwrap();
    }
    let flow = sim.flow().unwrap();
    let largest = flow
        .vortices()
        .iter()
        .map(|v| v.gamma.abs())
        .fold(0.0, f64::max);
    assert!(
        largest > 1e-3,
        "the C-start sheds real vorticity ({largest})"
    );
    // Bound + wake circulation is zero by construction of the shed vortex (a
    // bookkeeping check); what is left is the round-off of summing a few hundred
    // vortices.
    for o in &out {
        assert!(
            o.gamma_total.abs() <= 1e-12 * largest.max(1.0),
            "t = {}: Γ = {}",
            o.t,
            o.gamma_total
        );
    }
}

#[test]
fn a_mirrored_command_gives_a_mirrored_trajectory() {
    let a = run(cstart_config(), &cstart(0.8), 0.8);
    let b = run(cstart_config(), &cstart(-0.8), 0.8);
    // The skin is mirrored bit for bit, but the panel order runs the other way round
    // the mirrored body, so sums are taken in another order: agreement to round-off
    // growing over the run (≈1e-8 after 80 steps: the wake roll-up amplifies
    // round-off), seven orders below the motion itself (y ~ 0.1 m, θ ~ 1 rad).
    let mut worst: f64 = 0.0;
    for (p, m) in a.iter().zip(&b) {
        let diffs = [
            p.x - m.x,
            p.y + m.y,
            p.theta + m.theta,
            p.u - m.u,
            p.v + m.v,
            p.omega + m.omega,
            p.tail_root + m.tail_root,
            p.joint_torques[5] + m.joint_torques[5],
        ];
        worst = diffs.iter().fold(worst, |w, d| w.max(d.abs()));
    }
    let scale = a
        .iter()
        .map(|o| o.y.abs().max(o.theta.abs()))
        .fold(0.0, f64::max);
    assert!(scale > 0.05, "the maneuver turns the vehicle ({scale})");
    assert!(worst < 1e-7, "mirror mismatch {worst}");
}

#[test]
fn reruns_and_restored_states_are_bit_identical() {
    let a = run(cstart_config(), &cstart(1.0), 0.5);
    let b = run(cstart_config(), &cstart(1.0), 0.5);
    assert_eq!(a, b);

    let mut sim = Simulation::new(cstart_config()).unwrap();
    sim.command(SpineCommand::CStart {
        theta_max: 1.0,
        duration: 1.0,
    })
    .unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let saved = sim.save_state();
    let mut restored = Simulation::load_state(&saved).unwrap();
    let mut cloned = sim.clone();
    for _ in 0..20 {
        sim.step().unwrap();
        restored.step().unwrap();
        cloned.step().unwrap();
        assert_eq!(sim.outputs(), restored.outputs());
        assert_eq!(sim.outputs(), cloned.outputs());
    }
    assert!(Simulation::load_state(&saved[..saved.len() / 2]).is_err());
}

#[test]
fn commands_beyond_the_limits_are_rejected_and_change_nothing() {
    let mut sim = Simulation::new(cstart_config()).unwrap();
    let before = sim.outputs().clone();
    let e = sim
        .command(SpineCommand::TailRoot {
            angle: 1.1,
            ramp_time: 1.0,
        })
        .unwrap_err();
    assert!(e.to_string().contains("60"), "{e}");
    let e = sim
        .command(SpineCommand::CStart {
            theta_max: 1.5,
            duration: 2.0,
        })
        .unwrap_err();
    assert!(e.to_string().contains("80"), "{e}");
    let e = sim
        .command(SpineCommand::JointAngles {
            angles: [f64::NAN; 6],
        })
        .unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    assert_eq!(&before, sim.outputs());
    assert!(sim.step_by(0.0).is_err());
    assert!(sim.step_by(f64::NAN).is_err());
}
