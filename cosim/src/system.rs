//! The system description: what a system file (a Lua table, `docs/cosim.md`)
//! declares, checked for shape and ranges. Names are resolved against the FMUs
//! later (`crate::master`); every error names its key (`connections[3].to`).

use std::path::{Path, PathBuf};

use biofish::scripting::{Limits, Sandbox};
use mlua::{Function, Table, Value as LuaValue};

use crate::error::CosimError;
use crate::value::Value;

/// The co-simulation algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    /// Every FMU steps from the same inputs; all connections are transferred
    /// after all steps (libcosim's fixed-step algorithm).
    Jacobi,
    /// FMUs step one after another; an FMU's outputs are transferred as soon
    /// as it has stepped, so later FMUs see them within the same step.
    GaussSeidel,
}

impl Algorithm {
    /// The name used in system files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Jacobi => "jacobi",
            Algorithm::GaussSeidel => "gauss_seidel",
        }
    }
}

/// One FMU of the system.
#[derive(Clone, Debug)]
pub struct FmuSpec {
    /// Instance name (unique, no `.`).
    pub name: String,
    /// The `.fmu` file, resolved against the system file's directory.
    pub path: PathBuf,
    /// Parameter values, set before initialization, in name order.
    pub parameters: Vec<(String, Value)>,
    /// Start values of inputs, set in initialization mode, in name order.
    pub start: Vec<(String, Value)>,
}

/// A variable of an instance, written `instance.variable`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Endpoint {
    /// The instance name.
    pub instance: String,
    /// The variable name inside the FMU.
    pub variable: String,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}.{}", self.instance, self.variable)
    }
}

impl Endpoint {
    /// Splits `instance.variable` at the first `.`.
    pub fn parse(text: &str) -> Option<Endpoint> {
        let (instance, variable) = text.split_once('.')?;
        (!instance.is_empty() && !variable.is_empty()).then(|| Endpoint {
            instance: instance.to_string(),
            variable: variable.to_string(),
        })
    }
}

/// A connection from an output to an input: `to = factor · from + offset`
/// for Reals (factor 1, offset 0 otherwise).
#[derive(Clone, Debug)]
pub struct Connection {
    /// The output.
    pub from: Endpoint,
    /// The input.
    pub to: Endpoint,
    /// Linear scaling factor (Real only).
    pub factor: f64,
    /// Linear offset (Real only).
    pub offset: f64,
}

/// Step rejection: on `fmi2Discard` every FMU is rolled back and the step
/// retried with half the step, down to `min_step`.
#[derive(Clone, Copy, Debug)]
pub struct Rollback {
    /// The smallest step tried, s.
    pub min_step: f64,
}

/// The plots to draw.
#[derive(Clone, Debug, Default)]
pub struct Plots {
    /// (x, y) variables of a trajectory plot.
    pub trajectory: Option<(String, String)>,
    /// Columns plotted against time, one chart each.
    pub variables: Vec<String>,
}

/// A whole system file.
#[derive(Clone, Debug)]
pub struct System {
    /// The system file, for messages.
    pub file: String,
    /// The FMUs, in file order.
    pub fmus: Vec<FmuSpec>,
    /// The connections, in file order.
    pub connections: Vec<Connection>,
    /// Communication step, s.
    pub step: f64,
    /// Start time, s.
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// A declared Gauss–Seidel order (instance names), else derived.
    pub order: Option<Vec<String>>,
    /// Variables written to the CSV (`instance.variable`); empty: every output.
    pub record: Vec<String>,
    /// Columns the callback fills with `sys:record(name, value)`.
    pub derived: Vec<String>,
    /// Step rejection, if enabled.
    pub rollback: Option<Rollback>,
    /// The plots.
    pub plots: Plots,
}

impl System {
    /// Changes the stop time (the command line's `--stop`).
    pub fn set_stop(&mut self, stop: f64) -> Result<(), CosimError> {
        if !(stop > self.start) || !stop.is_finite() {
            return Err(CosimError::System {
                file: self.file.clone(),
                key: "stop (--stop)".into(),
                message: format!("must be after start = {}, not {stop}", self.start),
            });
        }
        self.stop = stop;
        Ok(())
    }
}

/// A system file evaluated in its sandbox: the description and the Lua
/// state that holds its `on_step` callback.
pub struct Loaded {
    /// The description.
    pub system: System,
    /// The sandbox the file ran in (the callback runs there too).
    pub sandbox: Sandbox,
    /// `on_step(t, sys)`, if given.
    pub on_step: Option<Function>,
}

/// Evaluates the system file at `path` in a fresh sandbox and checks it.
pub fn load(path: &Path) -> Result<Loaded, CosimError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CosimError::System {
        file: file.clone(),
        key: "(file)".into(),
        message: e.to_string(),
    })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    load_text(&file, &text, dir)
}

/// Evaluates system-file `text` (named `file`; FMU paths relative to `dir`).
pub fn load_text(file: &str, text: &str, dir: &Path) -> Result<Loaded, CosimError> {
    let err = |key: &str, message: String| CosimError::System {
        file: file.to_string(),
        key: key.to_string(),
        message,
    };
    let sandbox = Sandbox::new(Limits::default()).map_err(|e| err("(sandbox)", e.to_string()))?;
    let name = Path::new(file)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let value = sandbox
        .load(&name, text)
        .map_err(|m| err("(evaluation)", m))?;
    let LuaValue::Table(root) = value else {
        return Err(err(
            "(return value)",
            format!("a system file returns a table, not a {}", value.type_name()),
        ));
    };
    let p = Parser { file, dir };
    let system = p.system(&root)?;
    let on_step = match root
        .raw_get::<LuaValue>("on_step")
        .map_err(|e| err("on_step", e.to_string()))?
    {
        LuaValue::Nil => None,
        LuaValue::Function(f) => Some(f),
        other => {
            return Err(err(
                "on_step",
                format!("must be a function, not a {}", other.type_name()),
            ))
        }
    };
    Ok(Loaded {
        system,
        sandbox,
        on_step,
    })
}

const TOP_KEYS: [&str; 13] = [
    "fmus",
    "connections",
    "step",
    "start",
    "stop",
    "algorithm",
    "order",
    "record",
    "derived",
    "rollback",
    "plots",
    "on_step",
    "name",
];

struct Parser<'a> {
    file: &'a str,
    dir: &'a Path,
}

impl Parser<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> CosimError {
        CosimError::System {
            file: self.file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn get(&self, t: &Table, key: &str, at: &str) -> Result<LuaValue, CosimError> {
        t.raw_get::<LuaValue>(key)
            .map_err(|e| self.err(at, e.to_string()))
    }

    /// Rejects keys outside `known` (a misspelt key would otherwise be ignored).
    fn known_keys(&self, t: &Table, known: &[&str], at: &str) -> Result<(), CosimError> {
        for pair in t.clone().pairs::<LuaValue, LuaValue>() {
            let (k, _) = pair.map_err(|e| self.err(at, e.to_string()))?;
            let name = match &k {
                LuaValue::String(s) => s.to_string_lossy(),
                other => return Err(self.err(at, format!("unexpected {} key", other.type_name()))),
            };
            if !known.contains(&name.as_str()) {
                let key = if at.is_empty() {
                    name.clone()
                } else {
                    format!("{at}.{name}")
                };
                return Err(self.err(&key, format!("unknown key (known: {})", known.join(", "))));
            }
        }
        Ok(())
    }

    fn number(&self, v: LuaValue, key: &str) -> Result<f64, CosimError> {
        match v {
            LuaValue::Integer(i) => Ok(i as f64),
            LuaValue::Number(x) if x.is_finite() => Ok(x),
            LuaValue::Number(x) => Err(self.err(key, format!("must be finite, not {x}"))),
            other => Err(self.err(
                key,
                format!("must be a number, not a {}", other.type_name()),
            )),
        }
    }

    fn string(&self, v: LuaValue, key: &str) -> Result<String, CosimError> {
        match v {
            LuaValue::String(s) => Ok(s.to_string_lossy()),
            other => Err(self.err(
                key,
                format!("must be a string, not a {}", other.type_name()),
            )),
        }
    }

    fn table(&self, v: LuaValue, key: &str) -> Result<Table, CosimError> {
        match v {
            LuaValue::Table(t) => Ok(t),
            other => Err(self.err(key, format!("must be a table, not a {}", other.type_name()))),
        }
    }

    /// The entries of a sequence (1..n, no holes, nothing else).
    fn list(&self, t: &Table, key: &str) -> Result<Vec<LuaValue>, CosimError> {
        let n = t.raw_len();
        let mut count = 0;
        for pair in t.clone().pairs::<LuaValue, LuaValue>() {
            let (k, _) = pair.map_err(|e| self.err(key, e.to_string()))?;
            match k {
                LuaValue::Integer(i) if i >= 1 && (i as usize) <= n => count += 1,
                other => {
                    return Err(self.err(
                        key,
                        format!(
                            "must be a list; it has the key {}",
                            match other {
                                LuaValue::String(s) => format!("\"{}\"", s.to_string_lossy()),
                                o => o.type_name().to_string(),
                            }
                        ),
                    ))
                }
            }
        }
        if count != n {
            return Err(self.err(key, "must be a list without holes"));
        }
        (1..=n)
            .map(|i| {
                t.raw_get::<LuaValue>(i)
                    .map_err(|e| self.err(key, e.to_string()))
            })
            .collect()
    }

    fn strings(&self, v: LuaValue, key: &str) -> Result<Vec<String>, CosimError> {
        let t = self.table(v, key)?;
        self.list(&t, key)?
            .into_iter()
            .enumerate()
            .map(|(i, v)| self.string(v, &format!("{key}[{}]", i + 1)))
            .collect()
    }

    fn system(&self, root: &Table) -> Result<System, CosimError> {
        self.known_keys(root, &TOP_KEYS, "")?;
        let fmus_v = self.get(root, "fmus", "fmus")?;
        if fmus_v.is_nil() {
            return Err(self.err("fmus", "missing: a list of { name = ..., path = ... }"));
        }
        let fmus_t = self.table(fmus_v, "fmus")?;
        let mut fmus = Vec::new();
        for (i, v) in self.list(&fmus_t, "fmus")?.into_iter().enumerate() {
            let key = format!("fmus[{}]", i + 1);
            let fmu = self.fmu(v, &key)?;
            if fmus.iter().any(|f: &FmuSpec| f.name == fmu.name) {
                return Err(self.err(
                    &format!("{key}.name"),
                    format!("\"{}\" is the name of an earlier FMU", fmu.name),
                ));
            }
            fmus.push(fmu);
        }
        if fmus.is_empty() {
            return Err(self.err("fmus", "must list at least one FMU"));
        }
        let mut connections = Vec::new();
        match self.get(root, "connections", "connections")? {
            LuaValue::Nil => {}
            v => {
                let t = self.table(v, "connections")?;
                for (i, v) in self.list(&t, "connections")?.into_iter().enumerate() {
                    connections.push(self.connection(v, &format!("connections[{}]", i + 1))?);
                }
            }
        }
        let positive = |key: &str, v: LuaValue| -> Result<f64, CosimError> {
            if v.is_nil() {
                return Err(self.err(key, "missing"));
            }
            let x = self.number(v, key)?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(self.err(key, format!("must be > 0, not {x}")))
            }
        };
        let step = positive("step", self.get(root, "step", "step")?)?;
        let start = match self.get(root, "start", "start")? {
            LuaValue::Nil => 0.0,
            v => self.number(v, "start")?,
        };
        let stop = match self.get(root, "stop", "stop")? {
            LuaValue::Nil => return Err(self.err("stop", "missing")),
            v => self.number(v, "stop")?,
        };
        if stop <= start {
            return Err(self.err("stop", format!("must be after start = {start}, not {stop}")));
        }
        let algorithm = match self.get(root, "algorithm", "algorithm")? {
            LuaValue::Nil => Algorithm::Jacobi,
            v => match self.string(v, "algorithm")?.as_str() {
                "jacobi" => Algorithm::Jacobi,
                "gauss_seidel" => Algorithm::GaussSeidel,
                other => {
                    return Err(self.err(
                        "algorithm",
                        format!("\"{other}\" is not \"jacobi\" or \"gauss_seidel\""),
                    ))
                }
            },
        };
        let order = match self.get(root, "order", "order")? {
            LuaValue::Nil => None,
            v => {
                let order = self.strings(v, "order")?;
                let mut sorted = order.clone();
                sorted.sort();
                let mut names: Vec<String> = fmus.iter().map(|f| f.name.clone()).collect();
                names.sort();
                if sorted != names {
                    return Err(self.err(
                        "order",
                        format!(
                            "must name every FMU once ({}), not {}",
                            names.join(", "),
                            order.join(", ")
                        ),
                    ));
                }
                Some(order)
            }
        };
        let record = match self.get(root, "record", "record")? {
            LuaValue::Nil => Vec::new(),
            v => self.strings(v, "record")?,
        };
        let derived = match self.get(root, "derived", "derived")? {
            LuaValue::Nil => Vec::new(),
            v => self.strings(v, "derived")?,
        };
        let rollback = match self.get(root, "rollback", "rollback")? {
            LuaValue::Nil => None,
            v => {
                let t = self.table(v, "rollback")?;
                self.known_keys(&t, &["min_step"], "rollback")?;
                let min_step = positive(
                    "rollback.min_step",
                    self.get(&t, "min_step", "rollback.min_step")?,
                )?;
                if min_step > step {
                    return Err(self.err(
                        "rollback.min_step",
                        format!("must not exceed step = {step}, not {min_step}"),
                    ));
                }
                Some(Rollback { min_step })
            }
        };
        let plots = match self.get(root, "plots", "plots")? {
            LuaValue::Nil => Plots::default(),
            v => self.plots(v)?,
        };
        Ok(System {
            file: self.file.to_string(),
            fmus,
            connections,
            step,
            start,
            stop,
            algorithm,
            order,
            record,
            derived,
            rollback,
            plots,
        })
    }

    fn plots(&self, v: LuaValue) -> Result<Plots, CosimError> {
        let t = self.table(v, "plots")?;
        self.known_keys(&t, &["trajectory", "variables"], "plots")?;
        let trajectory = match self.get(&t, "trajectory", "plots.trajectory")? {
            LuaValue::Nil => None,
            v => {
                let xy = self.strings(v, "plots.trajectory")?;
                match <[String; 2]>::try_from(xy) {
                    Ok([x, y]) => Some((x, y)),
                    Err(_) => {
                        return Err(
                            self.err("plots.trajectory", "must be { \"inst.x\", \"inst.y\" }")
                        )
                    }
                }
            }
        };
        let variables = match self.get(&t, "variables", "plots.variables")? {
            LuaValue::Nil => Vec::new(),
            v => self.strings(v, "plots.variables")?,
        };
        Ok(Plots {
            trajectory,
            variables,
        })
    }

    fn fmu(&self, v: LuaValue, key: &str) -> Result<FmuSpec, CosimError> {
        let t = self.table(v, key)?;
        self.known_keys(&t, &["name", "path", "parameters", "start"], key)?;
        let name_key = format!("{key}.name");
        let name = match self.get(&t, "name", &name_key)? {
            LuaValue::Nil => return Err(self.err(&name_key, "missing")),
            v => self.string(v, &name_key)?,
        };
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(self.err(
                &name_key,
                format!("\"{name}\" must be letters, digits, `_` or `-` (no `.`)"),
            ));
        }
        let path_key = format!("{key}.path");
        let path = match self.get(&t, "path", &path_key)? {
            LuaValue::Nil => return Err(self.err(&path_key, "missing")),
            v => self.string(v, &path_key)?,
        };
        let path = self.dir.join(path);
        let parameters = self.values(&t, "parameters", key)?;
        let start = self.values(&t, "start", key)?;
        Ok(FmuSpec {
            name,
            path,
            parameters,
            start,
        })
    }

    /// A table of `name = value`, sorted by name (Lua tables have no order).
    fn values(
        &self,
        t: &Table,
        field: &str,
        key: &str,
    ) -> Result<Vec<(String, Value)>, CosimError> {
        let key = format!("{key}.{field}");
        let v = self.get(t, field, &key)?;
        if v.is_nil() {
            return Ok(Vec::new());
        }
        let t = self.table(v, &key)?;
        let mut out = Vec::new();
        for pair in t.pairs::<LuaValue, LuaValue>() {
            let (k, v) = pair.map_err(|e| self.err(&key, e.to_string()))?;
            let name = self.string(k, &key)?;
            let at = format!("{key}[\"{name}\"]");
            let value = Value::from_lua(&v).map_err(|m| self.err(&at, m))?;
            out.push((name, value));
        }
        out.sort_by(|a, b| a.0.cmp(&b.0));
        Ok(out)
    }

    fn connection(&self, v: LuaValue, key: &str) -> Result<Connection, CosimError> {
        let t = self.table(v, key)?;
        self.known_keys(&t, &["from", "to", "factor", "offset"], key)?;
        let endpoint = |field: &str| -> Result<Endpoint, CosimError> {
            let at = format!("{key}.{field}");
            let text = match self.get(&t, field, &at)? {
                LuaValue::Nil => return Err(self.err(&at, "missing")),
                v => self.string(v, &at)?,
            };
            Endpoint::parse(&text)
                .ok_or_else(|| self.err(&at, format!("\"{text}\" is not \"instance.variable\"")))
        };
        let from = endpoint("from")?;
        let to = endpoint("to")?;
        let scale = |field: &str, default: f64| -> Result<f64, CosimError> {
            match self.get(&t, field, &format!("{key}.{field}"))? {
                LuaValue::Nil => Ok(default),
                v => self.number(v, &format!("{key}.{field}")),
            }
        };
        Ok(Connection {
            from,
            to,
            factor: scale("factor", 1.0)?,
            offset: scale("offset", 0.0)?,
        })
    }
}
