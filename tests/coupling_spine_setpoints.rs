//! `SpineSetpoints`, the drive a guidance loop outside the simulation runs
//! (BioFishPilot.fmu), prescribes the joint angles the simulation itself
//! prescribes for the same commands at the same times: the same code path, so
//! the agreement is to round-off, not a tolerance of the method.

use biofish::coupling::{SimConfig, Simulation, SpineCommand, SpineSetpoints};
use biofish::geometry::LinkChain;

#[test]
fn setpoints_follow_the_simulations_own_schedule() {
    let config = SimConfig::default();
    let mut sim = Simulation::new(config.clone()).unwrap();
    let mut setpoints = SpineSetpoints::new(LinkChain::default_vehicle(), config.servo_frequency);
    let commands = [
        (
            0,
            SpineCommand::TailRoot {
                angle: 0.4,
                ramp_time: 0.5,
            },
        ),
        (
            30,
            SpineCommand::TailRoot {
                angle: -0.3,
                ramp_time: 0.4,
            },
        ),
        (
            60,
            SpineCommand::Undulate {
                amplitude: 0.2,
                frequency: 1.0,
            },
        ),
    ];
    let mut largest = 0.0f64;
    let mut moved = 0.0f64;
    for k in 0..400 {
        for (at, cmd) in &commands {
            if *at == k {
                sim.command(cmd.clone()).unwrap();
                setpoints.command(cmd, sim.time()).unwrap();
            }
        }
        sim.step().unwrap();
        let q = setpoints.at(sim.time());
        for (a, b) in q.iter().zip(sim.outputs().joint_angles) {
            largest = largest.max((a - b).abs());
            moved = moved.max(b.abs());
        }
    }
    assert!(moved > 0.05, "the spine did not move: {moved}");
    assert!(
        largest < 1e-12,
        "setpoints differ from the simulation by {largest} rad"
    );
}

#[test]
fn a_joint_angle_command_is_its_own_setpoint() {
    let mut setpoints = SpineSetpoints::new(LinkChain::default_vehicle(), 30.0);
    let angles = [0.1, -0.2, 0.05, 0.0, 0.3, -0.1];
    setpoints
        .command(&SpineCommand::JointAngles { angles }, 0.0)
        .unwrap();
    assert_eq!(setpoints.at(0.5), angles);
    let bad = SpineCommand::JointAngles {
        angles: [f64::NAN; 6],
    };
    assert!(setpoints.command(&bad, 0.5).is_err());
    assert_eq!(
        setpoints.at(0.6),
        angles,
        "a refused command changes nothing"
    );
}
