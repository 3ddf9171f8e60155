"""BioFish.fmu runs the seed's cases with the trained networks: the shipped
Eq. 40 navigation law (lua/ann/navigation_dt0.5.json, the network for the
mission's sample_time) steers navigation case 1, and
the Eq. 42 acceleration law's C-start runs as a mission_script."""

import numpy as np
from fmpy import simulate_fmu

DT = 0.01
OUTPUTS = ["x", "y", "speed", "tail_root_angle", "cross_track_error", "waypoint_index"]


def test_the_trained_navigation_law_follows_case_1_inside_the_fmu(fmu_path):
    r = simulate_fmu(fmu_path, stop_time=8.0, output_interval=0.05, output=OUTPUTS,
                     start_values={"dt": DT, "mission_script": "lua/missions/seed_navigation_1.lua"})
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), name
    # The law turns into the lane change (tail root moves, within the ±60° limit)
    # and follows it: the CLI run of the same mission stays within 0.31 m.
    assert np.ptp(r["tail_root_angle"]) > np.radians(5)
    assert np.max(np.abs(r["tail_root_angle"])) <= np.radians(60) + 1e-9
    assert np.max(np.abs(r["cross_track_error"])) < 0.5
    assert r["waypoint_index"][-1] >= 2
    assert r["y"][-1] > 1.0  # it has moved towards the lane at y = 3


def test_the_fast_start_mission_accelerates_inside_the_fmu(fmu_path):
    # The FMU's parameters define the vehicle: the case's 0.11 m/s and heading
    # are given as start values.
    r = simulate_fmu(fmu_path, stop_time=2.5, output_interval=0.05, output=OUTPUTS,
                     start_values={"dt": DT, "initial_speed": 0.11, "initial_heading": np.pi,
                                   "mission_script": "lua/missions/seed_acceleration_1.lua"})
    k = int(np.argmin(np.abs(r["time"] - 2.25)))
    # The CLI's biofish maneuver cstart (same C-start) gives 2.24 m/s at 2.25 s.
    assert abs(r["speed"][k] - 2.24) < 0.05, r["speed"][k]
    assert np.max(np.abs(r["tail_root_angle"])) > np.radians(79)
