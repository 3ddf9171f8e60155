//! The CPU, wall-clock and memory budgets a script runs under.
//!
//! The memory limit caps the whole Lua heap (the allocator refuses beyond it).
//! The instruction budget is counted by a VM count hook that fires every
//! [`HOOK_INTERVAL`] instructions: a call is stopped before it executes more
//! than `instructions` VM instructions. Library functions whose work grows with
//! their arguments (string patterns, `string.rep`, `table.sort`, …) charge that
//! work to the same budget (`super::hardening`, `super::pattern`). Behind the
//! count, a wall-clock watchdog checked at every hook stops a call that has run
//! longer than its deadline, whatever it spends the time in.
//!
//! Once a budget is exhausted it stays exhausted until the next call starts:
//! every later hook raises again, and `pcall`/`xpcall` re-raise the error, so a
//! script cannot catch its way past its budget.

use std::sync::atomic::{AtomicBool, AtomicI64, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use mlua::{HookTriggers, Lua, VmState};

/// Instructions charged for the host side of every guarded library call (the
/// argument checks and the call through the registry cost about as much as
/// that many VM instructions). Without it a loop of calls that do no work of
/// their own, `string.rep("", n)` for instance, runs several times longer per
/// budgeted instruction than plain Lua, and a loaded machine meets the
/// wall-clock watchdog before the instruction budget.
pub(crate) const HOST_CALL: i64 = 32;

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
    /// Wall-clock time allowed for one guidance call (the watchdog).
    pub wall_clock_per_call: Duration,
    /// Wall-clock time allowed for running the mission file and its modules.
    pub wall_clock_load: Duration,
}

impl Default for Limits {
    /// 32 MiB, 2·10⁶ instructions per guidance call (a few ms), 2·10⁷ to load;
    /// watchdog deadlines of 1 s per call and 10 s to load, far beyond what
    /// the instruction budgets take, so that only a script spending its time
    /// outside the count trips them.
    fn default() -> Self {
        Self {
            memory: 32 << 20,
            instructions_per_call: 2_000_000,
            instructions_load: 20_000_000,
            wall_clock_per_call: Duration::from_secs(1),
            wall_clock_load: Duration::from_secs(10),
        }
    }
}

/// The budget counter shared with the hook and the charged library functions.
#[derive(Debug)]
pub(crate) struct Budget {
    remaining: AtomicI64,
    limit: AtomicI64,
    /// Nanoseconds after `origin` at which the watchdog trips.
    deadline_ns: AtomicU64,
    /// The wall-clock allowance of the current call, ms (for the message).
    wall_ms: AtomicU64,
    origin: Instant,
    /// Set when the current call ran out of instructions or time.
    exhausted: AtomicBool,
    /// The message of that exhaustion.
    message: Mutex<String>,
    /// `file:line` of the Lua code running at the last hook, for errors
    /// (memory) that Lua reports without a position.
    last_position: Mutex<Option<String>>,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            remaining: AtomicI64::new(0),
            limit: AtomicI64::new(0),
            deadline_ns: AtomicU64::new(u64::MAX),
            wall_ms: AtomicU64::new(0),
            origin: Instant::now(),
            exhausted: AtomicBool::new(false),
            message: Mutex::new(String::new()),
            last_position: Mutex::new(None),
        }
    }
}

impl Budget {
    /// Starts a call that may run `instructions` VM instructions for at most `wall` of real time.
    pub(crate) fn start(&self, instructions: i64, wall: Duration) {
        self.limit.store(instructions, Ordering::Relaxed);
        self.remaining.store(instructions, Ordering::Relaxed);
        let now = self.origin.elapsed();
        let deadline = now.saturating_add(wall).as_nanos().min(u64::MAX as u128) as u64;
        self.deadline_ns.store(deadline, Ordering::Relaxed);
        self.wall_ms.store(
            wall.as_millis().min(u64::MAX as u128) as u64,
            Ordering::Relaxed,
        );
        self.exhausted.store(false, Ordering::Relaxed);
        *self.last_position.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }

    pub(crate) fn last_position(&self) -> Option<String> {
        self.last_position
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Instructions left in the current call (0 once exhausted).
    pub(crate) fn remaining(&self) -> i64 {
        if self.exhausted() {
            return 0;
        }
        self.remaining.load(Ordering::Relaxed).max(0)
    }

    /// True once the current call ran out of instructions or time.
    pub(crate) fn exhausted(&self) -> bool {
        self.exhausted.load(Ordering::Relaxed)
    }

    /// The message of the exhaustion (`instruction budget of N exceeded`, …).
    pub(crate) fn message(&self) -> String {
        self.message
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Marks the budget exhausted with the instruction-budget message and returns it.
    pub(crate) fn trip_instructions(&self) -> String {
        self.trip(format!(
            "instruction budget of {} exceeded",
            self.limit.load(Ordering::Relaxed)
        ))
    }

    fn trip(&self, message: String) -> String {
        self.remaining.store(i64::MIN / 2, Ordering::Relaxed);
        *self.message.lock().unwrap_or_else(|e| e.into_inner()) = message.clone();
        self.exhausted.store(true, Ordering::Relaxed);
        message
    }

    /// Charges `work` instructions of library work; an error message once the
    /// budget (or the wall clock) is exhausted.
    pub(crate) fn charge(&self, work: i64) -> Result<(), String> {
        if self.exhausted() {
            return Err(self.message());
        }
        let left = self.remaining.fetch_sub(work.max(0), Ordering::Relaxed) - work.max(0);
        if left < 0 {
            return Err(self.trip_instructions());
        }
        self.check_clock()
    }

    /// The watchdog: an error message once the call is past its deadline.
    pub(crate) fn check_clock(&self) -> Result<(), String> {
        let now = self.origin.elapsed().as_nanos().min(u64::MAX as u128) as u64;
        if now > self.deadline_ns.load(Ordering::Relaxed) {
            let ms = self.wall_ms.load(Ordering::Relaxed);
            return Err(self.trip(format!(
                "wall-clock limit of {} s exceeded (watchdog)",
                ms as f64 / 1000.0
            )));
        }
        Ok(())
    }

    /// The count hook's check: every [`HOOK_INTERVAL`] instructions.
    fn tick(&self) -> Result<(), String> {
        if self.exhausted() {
            return Err(self.message());
        }
        let left = self
            .remaining
            .fetch_sub(HOOK_INTERVAL as i64, Ordering::Relaxed)
            - HOOK_INTERVAL as i64;
        // Stop before the next interval would overrun the budget.
        if left < HOOK_INTERVAL as i64 {
            return Err(self.trip_instructions());
        }
        self.check_clock()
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
            match shared.tick() {
                Ok(()) => Ok(VmState::Continue),
                Err(message) => Err(mlua::Error::runtime(message)),
            }
        },
    );
    budget
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charges_beyond_the_budget_exhaust_it_until_the_next_call() {
        let b = Budget::default();
        b.start(100, Duration::from_secs(60));
        assert!(b.charge(60).is_ok());
        assert_eq!(b.remaining(), 40);
        let e = b.charge(41).unwrap_err();
        assert_eq!(e, "instruction budget of 100 exceeded");
        assert!(b.exhausted() && b.charge(0).is_err() && b.remaining() == 0);
        b.start(100, Duration::from_secs(60));
        assert!(!b.exhausted() && b.charge(100).is_ok());
    }

    #[test]
    fn the_watchdog_trips_after_its_deadline() {
        let b = Budget::default();
        b.start(i64::MAX / 4, Duration::ZERO);
        std::thread::sleep(Duration::from_millis(2));
        let e = b.check_clock().unwrap_err();
        assert_eq!(e, "wall-clock limit of 0 s exceeded (watchdog)");
        assert!(b.exhausted());
    }
}
