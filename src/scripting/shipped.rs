//! The repository's `lua/` folder, built into the library so that the
//! default mission runs from any directory. A test checks that this list
//! matches the folder file for file (the LuaLS stubs in `lua/types/` excepted).

macro_rules! shipped {
    ($($path:literal),* $(,)?) => {
        /// Every shipped file: its path under `lua/` and its text.
        pub const FILES: &[(&str, &str)] = &[$(($path, include_str!(concat!("../../lua/", $path)))),*];
    };
}

shipped![
    "ann/acceleration.json",
    "ann/acceleration.training.json",
    "ann/navigation_dt0.5.json",
    "ann/navigation_dt0.5.training.json",
    "ann/navigation_dt0.75.json",
    "ann/navigation_dt0.75.training.json",
    "ann/navigation_dt1.json",
    "ann/navigation_dt1.training.json",
    "ann/navigation_dt1.25.json",
    "ann/navigation_dt1.25.training.json",
    "ann/navigation_dt1.5.json",
    "ann/navigation_dt1.5.training.json",
    "controllers/ann.lua",
    "data/acceleration_test.json",
    "data/navigation_test.json",
    "guidance/ann_acceleration.lua",
    "guidance/ann_navigation.lua",
    "guidance/los.lua",
    "guidance/pure_pursuit.lua",
    "guidance/speed_schedule.lua",
    "guidance/steering.lua",
    "missions/ann_navigation.lua",
    "missions/burst_coast.lua",
    "missions/default.lua",
    "missions/pure_pursuit.lua",
    "missions/seed_acceleration_1.lua",
    "missions/seed_acceleration_1_swim.lua",
    "missions/seed_acceleration_2.lua",
    "missions/seed_navigation_1.lua",
    "missions/seed_navigation_1_slow.lua",
    "missions/seed_navigation_2.lua",
    "missions/seed_navigation_3.lua",
    "missions/square_los.lua",
    "path/switching.lua",
];

/// The shipped file at `rel` (relative to `lua/`).
pub fn file(rel: &str) -> Option<&'static str> {
    FILES.iter().find(|(p, _)| *p == rel).map(|(_, text)| *text)
}

/// The path of the default mission under `lua/`.
pub const DEFAULT_MISSION: &str = "missions/default.lua";
