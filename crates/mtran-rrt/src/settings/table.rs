//! The declared parameters (OMPL's `declareParam`): every planner setting once, with its
//! section, name, type, default, range and doc (the list itself is in `params.rs`).
//! Validation, the range messages, the `plan` command's flags, Python's keyword arguments
//! and a sweep's overrides are all made from [`PARAMS`].

pub use super::params::PARAMS;
use super::{PlannerKind, PlannerSettings};

/// The section a parameter belongs to (a section of `plan.json`'s `settings`, and the
/// nested form of a scenario's `planner`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Section {
    /// What every planner reads: which planner, and how long a step holds its input.
    Common,
    /// When a run stops, and how it runs: limits, seed, threads.
    Termination,
    /// The kinodynamic RRT's own parameters.
    Rrt,
    /// The model planner's own parameters.
    Model,
}

impl Section {
    /// The section's name: `termination`, `rrt`, `model` (`common` settings sit at the top).
    pub fn name(self) -> &'static str {
        match self {
            Section::Common => "common",
            Section::Termination => "termination",
            Section::Rrt => "rrt",
            Section::Model => "model",
        }
    }
}

/// A parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A count, a seed or a limit.
    Int(u64),
    /// A real number.
    Float(f64),
    /// A switch.
    Bool(bool),
    /// A planner kind.
    Kind(PlannerKind),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Int(v) => write!(f, "{v}"),
            Value::Float(v) => write!(f, "{v}"),
            Value::Bool(v) => write!(f, "{v}"),
            Value::Kind(k) => write!(f, "{k:?}"),
        }
    }
}

impl From<u64> for Value {
    fn from(v: u64) -> Self {
        Value::Int(v)
    }
}

impl From<usize> for Value {
    fn from(v: usize) -> Self {
        Value::Int(v as u64)
    }
}

impl From<i32> for Value {
    /// A whole number; a negative one becomes a [`Value::Float`], which no count accepts.
    fn from(v: i32) -> Self {
        if v >= 0 { Value::Int(v as u64) } else { Value::Float(v as f64) }
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Float(v)
    }
}

impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}

impl From<PlannerKind> for Value {
    fn from(v: PlannerKind) -> Self {
        Value::Kind(v)
    }
}

/// A parameter's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    /// [`Value::Int`].
    Int,
    /// [`Value::Float`].
    Float,
    /// [`Value::Bool`].
    Bool,
    /// [`Value::Kind`].
    Kind,
}

/// The allowed values of a number: `[min, max]`, each end open or closed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The lowest value.
    pub min: f64,
    /// Whether `min` itself is excluded.
    pub min_open: bool,
    /// The highest value.
    pub max: f64,
    /// Whether `max` itself is excluded.
    pub max_open: bool,
}

impl Range {
    pub(super) const fn closed(min: f64, max: f64) -> Self {
        Range { min, min_open: false, max, max_open: false }
    }
    pub(super) const fn open_closed(min: f64, max: f64) -> Self {
        Range { min, min_open: true, max, max_open: false }
    }
}

/// How a parameter's default comes about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Default {
    /// A fixed value.
    Fixed(Value),
    /// Derived from something else (the problem, the input set); the text says from what.
    /// The fixed value is what it is without that.
    Derived(Value, &'static str),
}

impl Default {
    /// The value.
    pub fn value(self) -> Value {
        match self {
            Default::Fixed(v) | Default::Derived(v, _) => v,
        }
    }
}

/// One declared parameter.
#[derive(Clone, Copy)]
pub struct Param {
    /// Its name: the field of a scenario's `planner`, the `plan` flag (`--` and dashes) and
    /// the Python keyword.
    pub name: &'static str,
    /// Its section.
    pub section: Section,
    /// Its type.
    pub ty: Type,
    /// Its default.
    pub default: Default,
    /// Its range (numbers); `None` for switches and kinds.
    pub range: Option<Range>,
    /// Its unit, for messages (`s`, `u`, `deg`, or empty).
    pub unit: &'static str,
    /// What the range leaves to say (`0: one per core`), for messages.
    pub note: &'static str,
    /// What it does.
    pub doc: &'static str,
    /// Reads it from settings.
    pub get: fn(&PlannerSettings) -> Value,
    /// Writes it into settings (a value of its type).
    pub set: fn(&mut PlannerSettings, Value),
}

impl std::fmt::Debug for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Param").field("name", &self.name).field("section", &self.section).finish_non_exhaustive()
    }
}

impl Param {
    /// The range as a message says it: `must be in (0, 60] s`, `must be in 1..=65536`.
    pub fn range_text(&self) -> String {
        let Some(r) = self.range else { return String::new() };
        let body = if self.ty == Type::Int {
            format!("{}..={}", r.min, r.max)
        } else {
            let (l, h) = (if r.min_open { "(" } else { "[" }, if r.max_open { ")" } else { "]" });
            format!("{l}{}, {}{h}", r.min, r.max)
        };
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let note = if self.note.is_empty() { String::new() } else { format!(" ({})", self.note) };
        format!("must be in {body}{unit}{note}")
    }

    /// Whether `v` is of this parameter's type and within its range.
    pub fn accepts(&self, v: Value) -> bool {
        let x = match (self.ty, v) {
            (Type::Int, Value::Int(n)) => n as f64,
            (Type::Float, Value::Float(x)) => x,
            (Type::Bool, Value::Bool(_)) | (Type::Kind, Value::Kind(_)) => return true,
            _ => return false,
        };
        let Some(r) = self.range else { return x.is_finite() };
        let lo = if r.min_open { x > r.min } else { x >= r.min };
        let hi = if r.max_open { x < r.max } else { x <= r.max };
        x.is_finite() && lo && hi
    }

    /// The value of `text` (a flag's argument) in this parameter's type.
    pub fn parse(&self, text: &str) -> Result<Value, String> {
        let t = text.trim();
        match self.ty {
            Type::Int => {
                t.parse().map(Value::Int).map_err(|_| format!("{} takes a whole number, not {t:?}", self.name))
            }
            Type::Float => t.parse().map(Value::Float).map_err(|_| format!("{} takes a number, not {t:?}", self.name)),
            Type::Bool => {
                t.parse().map(Value::Bool).map_err(|_| format!("{} takes true or false, not {t:?}", self.name))
            }
            Type::Kind => match t {
                "Model" | "model" => Ok(Value::Kind(PlannerKind::Model)),
                "Rrt" | "rrt" | "RRT" => Ok(Value::Kind(PlannerKind::Rrt)),
                _ => Err(format!("{} takes Model or Rrt, not {t:?}", self.name)),
            },
        }
    }
}

/// The parameter called `name`.
pub fn param(name: &str) -> Option<&'static Param> {
    PARAMS.iter().find(|p| p.name == name)
}

pub(super) fn int(v: Value) -> u64 {
    match v {
        Value::Int(n) => n,
        Value::Float(x) => x as u64,
        Value::Bool(b) => b as u64,
        Value::Kind(_) => 0,
    }
}

pub(super) fn float(v: Value) -> f64 {
    match v {
        Value::Float(x) => x,
        Value::Int(n) => n as f64,
        Value::Bool(b) => b as u8 as f64,
        Value::Kind(_) => f64::NAN,
    }
}

pub(super) fn flag(v: Value) -> bool {
    matches!(v, Value::Bool(true))
}
