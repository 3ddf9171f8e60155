//! The master: loads the FMUs of a [`System`], resolves every name against
//! them, initializes as libcosim does, and steps by Jacobi or Gauss–Seidel
//! with optional rollback (`docs/cosim.md`).
//!
//! Time is kept in integer nanoseconds, as libcosim keeps it, and handed to
//! the FMUs as `t = ns / 1e9` and `h = (t + h)ns / 1e9 − t`, the same doubles
//! libcosim passes, so that both masters make bit-identical calls.

use std::path::PathBuf;

use fmi::fmi2::schema::Causality;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::callback::{self, Control};
use crate::error::CosimError;
use crate::graph;
use crate::output::Recorder;
use crate::slave::{Slave, Var};
use crate::system::{Algorithm, Endpoint, Loaded, System};
use crate::value::{Kind, Value};

/// A connection resolved to slave indices and variables.
#[derive(Clone, Debug)]
pub struct Link {
    /// Source slave.
    pub from: usize,
    /// Source output.
    pub from_var: Var,
    /// Target slave.
    pub to: usize,
    /// Target input.
    pub to_var: Var,
    /// Scaling (Real).
    pub factor: f64,
    /// Offset (Real).
    pub offset: f64,
}

/// A system with its FMUs loaded and every name resolved.
pub struct Resolved {
    /// The description.
    pub system: System,
    /// The instances, in file order.
    pub slaves: Vec<Slave>,
    /// The connections.
    pub links: Vec<Link>,
    /// Parameters per slave (set before initialization).
    pub parameters: Vec<Vec<(Var, Value)>>,
    /// Start values per slave (set in initialization mode).
    pub starts: Vec<Vec<(Var, Value)>>,
    /// Recorded columns: (slave, variable).
    pub record: Vec<(usize, Var)>,
    /// Gauss–Seidel order (slave indices); file order for Jacobi.
    pub order: Vec<usize>,
    /// Jacobi: the recorded values read at the end of the last step, before
    /// its transfer (libcosim's observer sees the outputs cached then).
    ended: Option<Vec<f64>>,
}

/// Options of a run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Output directory.
    pub out: PathBuf,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// Snapshot interval, s: sets `snapshot_interval` and `snapshot_file` =
    /// `OUT/<instance>.snapshots.jsonl` (the convention of docs/fmu.md) on
    /// every FMU that has both (BioFish.fmu).
    pub snapshots: Option<f64>,
}

/// How a run ended.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Time reached, s.
    pub end_time: f64,
    /// Communication steps taken (retried halves counted).
    pub steps: u64,
    /// Rollbacks made: (time, instance, step tried, message).
    pub retries: Vec<String>,
    /// Why the run stopped early, if the callback stopped it.
    pub stopped: Option<String>,
}

fn key_err(system: &System, key: String, message: String) -> CosimError {
    CosimError::System {
        file: system.file.clone(),
        key,
        message,
    }
}

/// Finds `endpoint` among `slaves`: (slave index, variable), or a message.
pub fn find(slaves: &[Slave], endpoint: &Endpoint) -> Result<(usize, Var), String> {
    let Some(i) = slaves.iter().position(|s| s.name == endpoint.instance) else {
        let names: Vec<&str> = slaves.iter().map(|s| s.name.as_str()).collect();
        return Err(format!(
            "no FMU instance \"{}\" (the instances are {})",
            endpoint.instance,
            names.join(", ")
        ));
    };
    match slaves[i].var(&endpoint.variable) {
        Some(v) => Ok((i, v.clone())),
        None => Err(format!(
            "no variable \"{}\" in {}",
            endpoint.variable,
            slaves[i].label()
        )),
    }
}

/// Loads every FMU and resolves the system's names, types and causalities.
pub fn resolve(system: System) -> Result<Resolved, CosimError> {
    let mut slaves = Vec::new();
    for spec in &system.fmus {
        slaves.push(Slave::load(spec)?);
    }
    let mut links: Vec<Link> = Vec::new();
    for (k, c) in system.connections.iter().enumerate() {
        let key = |field: &str| format!("connections[{}].{field}", k + 1);
        let (from, from_var) =
            find(&slaves, &c.from).map_err(|m| key_err(&system, key("from"), m))?;
        let (to, to_var) = find(&slaves, &c.to).map_err(|m| key_err(&system, key("to"), m))?;
        if from_var.causality != Causality::Output {
            return Err(key_err(
                &system,
                key("from"),
                format!(
                    "{} is {} of {}, not an output",
                    c.from.variable,
                    from_var.causality_phrase(),
                    slaves[from].label()
                ),
            ));
        }
        if to_var.causality != Causality::Input {
            return Err(key_err(
                &system,
                key("to"),
                format!(
                    "{} is {} of {}, not an input",
                    c.to.variable,
                    to_var.causality_phrase(),
                    slaves[to].label()
                ),
            ));
        }
        if from_var.kind.wire() != to_var.kind.wire() {
            return Err(key_err(
                &system,
                key("to"),
                format!(
                    "type mismatch: {} is {}, {} is {}",
                    c.from,
                    from_var.kind.name(),
                    c.to,
                    to_var.kind.name()
                ),
            ));
        }
        if from_var.kind != Kind::Real && (c.factor != 1.0 || c.offset != 0.0) {
            return Err(key_err(
                &system,
                key("factor"),
                format!(
                    "linear scaling needs Reals; {} is {}",
                    c.from,
                    from_var.kind.name()
                ),
            ));
        }
        if let Some(j) = links
            .iter()
            .position(|l| l.to == to && l.to_var.vr == to_var.vr)
        {
            return Err(key_err(
                &system,
                key("to"),
                format!("{} is already fed by connections[{}]", c.to, j + 1),
            ));
        }
        links.push(Link {
            from,
            from_var,
            to,
            to_var,
            factor: c.factor,
            offset: c.offset,
        });
    }
    let mut parameters = Vec::new();
    let mut starts = Vec::new();
    for (i, spec) in system.fmus.iter().enumerate() {
        let values = |field: &str, list: &[(String, Value)], want: Causality| {
            let mut out = Vec::new();
            for (name, value) in list {
                let key = format!("fmus[{}].{field}[\"{name}\"]", i + 1);
                let var = slaves[i]
                    .var(name)
                    .ok_or_else(|| {
                        key_err(
                            &system,
                            key.clone(),
                            format!("no variable \"{name}\" in {}", slaves[i].label()),
                        )
                    })?
                    .clone();
                if var.causality != want {
                    return Err(key_err(
                        &system,
                        key,
                        format!(
                            "{name} is {} of {}; `{field}` takes {}s",
                            var.causality_phrase(),
                            slaves[i].label(),
                            if want == Causality::Input {
                                "input"
                            } else {
                                "parameter"
                            }
                        ),
                    ));
                }
                let typed = value.coerce(var.kind).ok_or_else(|| {
                    key_err(
                        &system,
                        key.clone(),
                        format!("{name} is {}, not {value}", var.kind.name()),
                    )
                })?;
                out.push((var, typed));
            }
            Ok(out)
        };
        parameters.push(values(
            "parameters",
            &spec.parameters,
            Causality::Parameter,
        )?);
        starts.push(values("start", &spec.start, Causality::Input)?);
    }
    let mut record = Vec::new();
    if system.record.is_empty() {
        for (i, s) in slaves.iter().enumerate() {
            record.extend(s.outputs().into_iter().map(|v| (i, v)));
        }
    } else {
        for (k, name) in system.record.iter().enumerate() {
            let key = format!("record[{}]", k + 1);
            let endpoint = Endpoint::parse(name).ok_or_else(|| {
                key_err(
                    &system,
                    key.clone(),
                    format!("\"{name}\" is not \"instance.variable\""),
                )
            })?;
            record.push(find(&slaves, &endpoint).map_err(|m| key_err(&system, key, m))?);
        }
    }
    let columns: Vec<String> = record
        .iter()
        .map(|(i, v)| format!("{}.{}", slaves[*i].name, v.name))
        .collect();
    for (k, d) in system.derived.iter().enumerate() {
        if columns.contains(d) || system.derived[..k].contains(d) {
            return Err(key_err(
                &system,
                format!("derived[{}]", k + 1),
                format!("\"{d}\" is already a column"),
            ));
        }
    }
    if let Some(rb) = &system.rollback {
        let lacking: Vec<String> = slaves
            .iter()
            .filter(|s| !s.can_get_set_state)
            .map(Slave::label)
            .collect();
        if !lacking.is_empty() {
            return Err(key_err(
                &system,
                "rollback".into(),
                format!(
                    "rollback (min_step {}) needs canGetAndSetFMUstate from every FMU; {} do not declare it",
                    rb.min_step,
                    lacking.join(", ")
                ),
            ));
        }
    }
    let order = match (system.algorithm, &system.order) {
        (Algorithm::Jacobi, _) => (0..slaves.len()).collect(),
        (Algorithm::GaussSeidel, Some(names)) => names
            .iter()
            .map(|n| slaves.iter().position(|s| &s.name == n).unwrap_or(0))
            .collect(),
        (Algorithm::GaussSeidel, None) => {
            let edges: Vec<(usize, usize)> = links.iter().map(|l| (l.from, l.to)).collect();
            graph::topological_order(slaves.len(), &edges).map_err(|cycle| {
                let names: Vec<&str> = cycle.iter().map(|&i| slaves[i].name.as_str()).collect();
                key_err(
                    &system,
                    "algorithm".into(),
                    format!(
                        "gauss_seidel: the connections form a loop {}; its order is ambiguous: declare `order = {{ ... }}` to break it",
                        names.join(" -> ")
                    ),
                )
            })?
        }
    };
    Ok(Resolved {
        system,
        slaves,
        links,
        parameters,
        starts,
        record,
        order,
        ended: None,
    })
}

/// Nanoseconds of `t` seconds, rounded.
pub fn nanos(t: f64) -> i64 {
    (t * 1e9).round() as i64
}

/// Seconds of `ns` nanoseconds, as libcosim converts them.
pub fn seconds(ns: i64) -> f64 {
    ns as f64 / 1e9
}

impl Resolved {
    /// Column names after `time`: the recorded variables, then the derived ones.
    pub fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = self
            .record
            .iter()
            .map(|(i, v)| format!("{}.{}", self.slaves[*i].name, v.name))
            .collect();
        c.extend(self.system.derived.iter().cloned());
        c
    }

    /// Transfers the links out of slaves `from` (all if `None`): every output
    /// is read before any input is set, so an output that depends directly on
    /// an input (CurrentModel.fmu's current on the fish's `y`) is passed on as
    /// it was at the end of the step, as libcosim passes its cached outputs,
    /// whatever the order of the connections.
    fn transfer(&mut self, only_from: Option<usize>, t: f64) -> Result<(), CosimError> {
        let mut values = Vec::with_capacity(self.links.len());
        for l in &self.links {
            if only_from.is_some_and(|f| f != l.from) {
                continue;
            }
            let value = match self.slaves[l.from].get(&l.from_var, t)? {
                // libcosim's linear transformation: offset + factor * input.
                Value::Real(x) if l.factor != 1.0 || l.offset != 0.0 => {
                    Value::Real(l.offset + l.factor * x)
                }
                v => v,
            };
            values.push((l.to, l.to_var.clone(), value));
        }
        for (to, var, value) in values {
            self.slaves[to].set(&var, &value, t)?;
        }
        Ok(())
    }

    /// Instantiated → initialized, in libcosim's sequence: parameters before
    /// `fmi2SetupExperiment`; in initialization mode the start values, then N
    /// rounds (N = number of FMUs) of reading outputs and transferring every
    /// connection; `fmi2ExitInitializationMode`; one more transfer.
    fn initialize(&mut self) -> Result<(), CosimError> {
        let (start, stop) = (seconds(nanos(self.system.start)), self.system.stop);
        for i in 0..self.slaves.len() {
            for (var, value) in self.parameters[i].clone() {
                self.slaves[i].set(&var, &value, start)?;
            }
            self.slaves[i].enter_initialization(start, stop)?;
        }
        for i in 0..self.slaves.len() {
            for (var, value) in self.starts[i].clone() {
                self.slaves[i].set(&var, &value, start)?;
            }
        }
        for _ in 0..self.slaves.len() {
            self.transfer(None, start)?;
        }
        for s in &mut self.slaves {
            s.exit_initialization(start)?;
        }
        self.transfer(None, start)
    }

    /// One communication step from `t_ns` by `h_ns`: `Ok(None)` when done,
    /// `Ok(Some((instance, messages)))` when an FMU discarded it.
    fn try_step(
        &mut self,
        t_ns: i64,
        h_ns: i64,
    ) -> Result<Option<(usize, Vec<String>)>, CosimError> {
        let t = seconds(t_ns);
        let h = seconds(t_ns + h_ns) - t;
        match self.system.algorithm {
            Algorithm::Jacobi => {
                let mut discarded = None;
                for i in 0..self.slaves.len() {
                    if let Err(log) = self.slaves[i].do_step(t, h)? {
                        discarded.get_or_insert((i, log));
                    }
                }
                if discarded.is_some() {
                    return Ok(discarded);
                }
                self.ended = Some(self.read_record(t + h)?);
                self.transfer(None, t + h)?;
            }
            Algorithm::GaussSeidel => {
                for k in 0..self.order.len() {
                    let i = self.order[k];
                    if let Err(log) = self.slaves[i].do_step(t, h)? {
                        return Ok(Some((i, log)));
                    }
                    self.transfer(Some(i), t + h)?;
                }
            }
        }
        Ok(None)
    }

    /// Advances from `t_ns` by `h_ns`, halving on discard (rollback), calling
    /// `after` at every accepted communication point.
    fn advance(
        &mut self,
        t_ns: i64,
        h_ns: i64,
        outcome: &mut Outcome,
        after: &mut dyn FnMut(&mut Resolved, i64) -> Result<Control, CosimError>,
    ) -> Result<Control, CosimError> {
        let t = seconds(t_ns);
        let rollback = self.system.rollback;
        if rollback.is_some() {
            for s in &mut self.slaves {
                s.save_state(t)?;
            }
        }
        let Some((i, log)) = self.try_step(t_ns, h_ns)? else {
            outcome.steps += 1;
            return after(self, t_ns + h_ns);
        };
        let Some(rb) = rollback else {
            return Err(CosimError::Fmu {
                instance: self.slaves[i].name.clone(),
                call: "fmi2DoStep".into(),
                status: "fmi2Discard".into(),
                time: t,
                log: [log, vec!["(no `rollback` in the system file)".into()]].concat(),
            });
        };
        let half = h_ns / 2;
        if seconds(half) < rb.min_step || half == 0 {
            return Err(CosimError::StepFloor {
                instance: self.slaves[i].name.clone(),
                time: t,
                min_step: rb.min_step,
                log,
            });
        }
        let line = format!(
            "t = {t}: {} discarded a step of {} s ({}); every FMU rolled back, retrying with {} s",
            self.slaves[i].name,
            seconds(h_ns),
            log.join("; "),
            seconds(half)
        );
        eprintln!("rollback: {line}");
        outcome.retries.push(line);
        for s in &mut self.slaves {
            s.restore_state(t)?;
        }
        match self.advance(t_ns, half, outcome, after)? {
            Control::Continue => self.advance(t_ns + half, h_ns - half, outcome, after),
            stop => Ok(stop),
        }
    }

    /// The recorded variables at `t`: under Jacobi as they were at the end of
    /// the step, before the transfer (an output that depends directly on an
    /// input shows the value that was passed on), else as they are now.
    fn sample(&mut self, t: f64) -> Result<Vec<f64>, CosimError> {
        match self.ended.take() {
            Some(values) => Ok(values),
            None => self.read_record(t),
        }
    }

    /// Reads the recorded variables now.
    fn read_record(&mut self, t: f64) -> Result<Vec<f64>, CosimError> {
        let mut out = Vec::with_capacity(self.record.len());
        for k in 0..self.record.len() {
            let (i, var) = (self.record[k].0, self.record[k].1.clone());
            out.push(self.slaves[i].get(&var, t)?.as_f64());
        }
        Ok(out)
    }
}

/// Runs a loaded system into `opts.out`; the CSV, plots and summary are
/// written also when the run fails (with the rows up to the failure).
pub fn run(loaded: Loaded, opts: &Options) -> Result<Outcome, CosimError> {
    let Loaded {
        system,
        sandbox,
        on_step,
    } = loaded;
    let mut sys = resolve(system)?;
    if let Some(every) = opts.snapshots {
        snapshots(&mut sys, every, &opts.out)?;
    }
    let columns = sys.columns();
    let mut recorder = Recorder::create(&opts.out, columns.clone())?;
    let mut outcome = Outcome {
        end_time: sys.system.start,
        steps: 0,
        retries: Vec::new(),
        stopped: None,
    };
    let wall = std::time::Instant::now();
    let result = stepping(
        &mut sys,
        &sandbox,
        on_step.as_ref(),
        &mut recorder,
        &mut outcome,
        opts,
    );
    for s in &mut sys.slaves {
        s.terminate();
    }
    let (trajectory, variables) = plot_spec(&sys, &columns);
    let plots = recorder.plots(trajectory.as_ref(), &variables);
    let summary = json!({
        "system": sys.system.file,
        "algorithm": sys.system.algorithm.name(),
        "order": sys.order.iter().map(|&i| sys.slaves[i].name.clone()).collect::<Vec<_>>(),
        "step": sys.system.step,
        "start": sys.system.start,
        "stop": sys.system.stop,
        "end_time": outcome.end_time,
        "steps": outcome.steps,
        "status": match (&result, &outcome.stopped) {
            (Err(_), _) => "failed",
            (Ok(_), Some(_)) => "stopped",
            (Ok(_), None) => "completed",
        },
        "error": result.as_ref().err().map(|e| e.to_string()),
        "stopped": outcome.stopped,
        "retries": outcome.retries,
        "wall_clock_s": wall.elapsed().as_secs_f64(),
        "fmus": sys.slaves.iter().map(|s| json!({
            "name": s.name,
            "file": s.file,
            "model_name": s.model_description().model_name,
            "guid": s.model_description().guid,
            "log": s.log.iter().take(200).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "final": recorder.last().into_iter().map(|(c, v)| (c, json!(v))).collect::<serde_json::Map<_, _>>(),
        "plots": plots.as_ref().ok(),
    });
    recorder.summary(&summary)?;
    result?;
    plots?;
    Ok(outcome)
}

/// Adds the snapshot parameters to every FMU that has them.
fn snapshots(sys: &mut Resolved, every: f64, out: &std::path::Path) -> Result<(), CosimError> {
    let bad = |message: String| CosimError::System {
        file: sys.system.file.clone(),
        key: "--snapshots".into(),
        message,
    };
    if !(every > 0.0 && every.is_finite()) {
        return Err(bad(format!("must be > 0, not {every}")));
    }
    let dir = std::path::absolute(out).map_err(|e| CosimError::output(out, e))?;
    let mut any = false;
    for (i, s) in sys.slaves.iter().enumerate() {
        let (Some(interval), Some(file)) = (s.var("snapshot_interval"), s.var("snapshot_file"))
        else {
            continue;
        };
        let path = dir.join(format!("{}.snapshots.jsonl", s.name));
        sys.parameters[i].push((interval.clone(), Value::Real(every)));
        sys.parameters[i].push((file.clone(), Value::String(path.display().to_string())));
        any = true;
    }
    if any {
        Ok(())
    } else {
        Err(bad(
            "no FMU of the system has the parameters snapshot_interval and snapshot_file".into(),
        ))
    }
}

/// The plots: the system's, else a trajectory of the first instance with
/// recorded `x` and `y`, and the first six other columns against time.
fn plot_spec(sys: &Resolved, columns: &[String]) -> (Option<(String, String)>, Vec<String>) {
    let p = &sys.system.plots;
    let trajectory = p.trajectory.clone().or_else(|| {
        sys.slaves.iter().find_map(|s| {
            let (x, y) = (format!("{}.x", s.name), format!("{}.y", s.name));
            (columns.contains(&x) && columns.contains(&y)).then_some((x, y))
        })
    });
    let variables = if p.variables.is_empty() {
        columns
            .iter()
            .filter(|c| trajectory.as_ref().is_none_or(|(x, y)| c != &x && c != &y))
            .take(6)
            .cloned()
            .collect()
    } else {
        p.variables.clone()
    };
    (trajectory, variables)
}

fn stepping(
    sys: &mut Resolved,
    sandbox: &biofish::scripting::Sandbox,
    on_step: Option<&mlua::Function>,
    recorder: &mut Recorder,
    outcome: &mut Outcome,
    opts: &Options,
) -> Result<(), CosimError> {
    sys.initialize()?;
    let (t0, stop, h) = (
        nanos(sys.system.start),
        nanos(sys.system.stop),
        nanos(sys.system.step).max(1),
    );
    let bar = if opts.progress {
        ProgressBar::new((stop - t0).max(0) as u64 / 1_000_000)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {msg} simulated s  [{elapsed_precise} / ~{eta}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let derived_count = sys.system.derived.len();
    let reached = std::cell::Cell::new(t0);
    let mut at_point = |sys: &mut Resolved, t_ns: i64| -> Result<Control, CosimError> {
        let t = seconds(t_ns);
        // The row shows the system as the step left it, before the callback
        // acts at `t` (its changes show from the next row on).
        let mut row = sys.sample(t)?;
        let mut derived = vec![f64::NAN; derived_count];
        let control = match on_step {
            Some(f) => callback::call(sandbox, f, sys, t, &mut derived)?,
            None => Control::Continue,
        };
        row.extend(derived);
        recorder.row(t, &row)?;
        reached.set(t_ns);
        bar.set_position((t_ns - t0).max(0) as u64 / 1_000_000);
        bar.set_message(format!("{t:.2}"));
        Ok(control)
    };
    let result = (|| {
        if let Control::Stop(reason) = at_point(sys, t0)? {
            outcome.stopped = Some(reason);
            return Ok(());
        }
        let mut t_ns = t0;
        while t_ns < stop {
            let step = h.min(stop - t_ns);
            if let Control::Stop(reason) = sys.advance(t_ns, step, outcome, &mut at_point)? {
                outcome.stopped = Some(reason);
                break;
            }
            t_ns += step;
        }
        Ok(())
    })();
    bar.finish_and_clear();
    outcome.end_time = seconds(reached.get());
    result
}
