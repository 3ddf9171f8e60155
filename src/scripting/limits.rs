//! The CPU and memory budgets a script runs under.
//!
//! The memory limit caps the whole Lua heap (the allocator refuses beyond it).
//! The instruction budget is counted by a VM count hook that fires every
//! [`HOOK_INTERVAL`] instructions: a call is stopped before it executes more
//! than `instructions` VM instructions. Time spent inside Rust functions called
//! from Lua (network evaluation, path geometry) is not counted; they are short.

use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::{Arc, Mutex};

use mlua::{HookTriggers, Lua, VmState};

/// VM instructions between two checks of the budget.
pub const HOOK_INTERVAL: u32 = 1000;

/// Budgets of one pilot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lua heap limit, bytes.
    pub memory: usize,
    /// VM instructions allowed for one guidance call.
    pub instructions_per_call: i64,
    /// VM instructions allowed for running the mission file and its modules.
    pub instructions_load: i64,
}

impl Default for Limits {
    /// 32 MiB, 2·10⁶ instructions per guidance call (a few ms), 2·10⁷ to load.
    fn default() -> Self {
        Self {
            memory: 32 << 20,
            instructions_per_call: 2_000_000,
            instructions_load: 20_000_000,
        }
    }
}

/// The budget counter shared with the hook.
#[derive(Debug, Default)]
pub(crate) struct Budget {
    remaining: AtomicI64,
    limit: AtomicI64,
    /// `file:line` of the Lua code running at the last hook, for errors
    /// (memory) that Lua reports without a position.
    last_position: Mutex<Option<String>>,
}

impl Budget {
    /// Starts a call that may run `instructions` VM instructions.
    pub(crate) fn start(&self, instructions: i64) {
        self.limit.store(instructions, Ordering::Relaxed);
        self.remaining.store(instructions, Ordering::Relaxed);
        *self.last_position.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }

    pub(crate) fn last_position(&self) -> Option<String> {
        self.last_position
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }
}

/// Installs the count hook on `lua`.
pub(crate) fn install(lua: &Lua) -> Arc<Budget> {
    let budget = Arc::new(Budget::default());
    let shared = Arc::clone(&budget);
    lua.set_hook(
        HookTriggers::new().every_nth_instruction(HOOK_INTERVAL),
        move |_lua, debug| {
            let position = format!(
                "{}:{}",
                debug.source().short_src.unwrap_or_default(),
                debug.curr_line()
            );
            *shared
                .last_position
                .lock()
                .unwrap_or_else(|e| e.into_inner()) = Some(position);
            let left = shared
                .remaining
                .fetch_sub(HOOK_INTERVAL as i64, Ordering::Relaxed)
                - HOOK_INTERVAL as i64;
            // Stop before the next interval would overrun the budget.
            if left < HOOK_INTERVAL as i64 {
                shared.remaining.store(i64::MIN / 2, Ordering::Relaxed);
                return Err(mlua::Error::runtime(format!(
                    "instruction budget of {} exceeded",
                    shared.limit.load(Ordering::Relaxed)
                )));
            }
            Ok(VmState::Continue)
        },
    );
    budget
}
