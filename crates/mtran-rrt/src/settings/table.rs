//! The declared parameters (OMPL's `declareParam`): every planner setting once, with its
//! section, name, type, default, range and doc. Validation, the range messages, the `plan`
//! command's flags, Python's keyword arguments and a sweep's overrides are all made from
//! [`PARAMS`].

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
    const fn closed(min: f64, max: f64) -> Self {
        Range { min, min_open: false, max, max_open: false }
    }
    const fn open_closed(min: f64, max: f64) -> Self {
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

fn int(v: Value) -> u64 {
    match v {
        Value::Int(n) => n,
        Value::Float(x) => x as u64,
        Value::Bool(b) => b as u64,
        Value::Kind(_) => 0,
    }
}

fn float(v: Value) -> f64 {
    match v {
        Value::Float(x) => x,
        Value::Int(n) => n as f64,
        Value::Bool(b) => b as u8 as f64,
        Value::Kind(_) => f64::NAN,
    }
}

fn flag(v: Value) -> bool {
    matches!(v, Value::Bool(true))
}

/// The longest `dt`, s: a minute holds one input for dozens of oscillator periods.
const MAX_DT: f64 = 60.0;
/// The highest iteration, rollout, node and expansion limit.
const MAX_COUNT: f64 = 100_000_000.0;
/// The longest time limit, s (a week).
const MAX_TIME_LIMIT: f64 = 604_800.0;

macro_rules! p {
    ($name:ident, $section:ident, Int, $default:expr, $range:expr, $unit:expr, $note:expr, $doc:expr, $($path:ident).+) => {
        Param {
            name: stringify!($name),
            section: Section::$section,
            ty: Type::Int,
            default: Default::Fixed(Value::Int($default)),
            range: Some($range),
            unit: $unit,
            note: $note,
            doc: $doc,
            get: |s| Value::Int(s.$($path).+ as u64),
            set: |s, v| s.$($path).+ = int(v) as _,
        }
    };
    ($name:ident, $section:ident, Float, $default:expr, $range:expr, $unit:expr, $note:expr, $doc:expr, $($path:ident).+) => {
        Param {
            name: stringify!($name),
            section: Section::$section,
            ty: Type::Float,
            default: Default::Fixed(Value::Float($default)),
            range: Some($range),
            unit: $unit,
            note: $note,
            doc: $doc,
            get: |s| Value::Float(s.$($path).+),
            set: |s, v| s.$($path).+ = float(v),
        }
    };
    ($name:ident, $section:ident, Bool, $default:expr, $doc:expr, $($path:ident).+) => {
        Param {
            name: stringify!($name),
            section: Section::$section,
            ty: Type::Bool,
            default: Default::Fixed(Value::Bool($default)),
            range: None,
            unit: "",
            note: "",
            doc: $doc,
            get: |s| Value::Bool(s.$($path).+),
            set: |s, v| s.$($path).+ = flag(v),
        }
    };
}

/// Every planner setting, once.
pub const PARAMS: &[Param] = &[
    Param {
        name: "kind",
        section: Section::Common,
        ty: Type::Kind,
        default: Default::Fixed(Value::Kind(PlannerKind::Model)),
        range: None,
        unit: "",
        note: "",
        doc: "Which planner runs: Model (the model planner, the default) or Rrt (the paper's kinodynamic RRT).",
        get: |s| Value::Kind(s.kind),
        set: |s, v| {
            if let Value::Kind(k) = v {
                s.kind = k
            }
        },
    },
    p!(
        dt,
        Common,
        Float,
        2.0,
        Range::open_closed(0.0, MAX_DT),
        "s",
        "",
        "Duration each input is held for (one planning step).",
        dt
    ),
    p!(
        max_iterations,
        Termination,
        Int,
        2000,
        Range::closed(1.0, MAX_COUNT),
        "",
        "",
        "Iteration limit (the RRT's extensions; the model planner's executed steps, discarded ones included).",
        termination.max_iterations
    ),
    p!(
        max_rollouts,
        Termination,
        Int,
        100_000_000,
        Range::closed(1.0, MAX_COUNT),
        "",
        "",
        "Physics rollout budget: planning stops once this many propagations were made (checked before each RRT \
        iteration and connect step, so a batch may end past it by less than one batch).",
        termination.max_rollouts
    ),
    p!(
        max_nodes,
        Termination,
        Int,
        1_000_000,
        Range::closed(1.0, MAX_COUNT),
        "",
        "",
        "Limit on the vertices of the tree (about 1.8 KB each for the nine-module robot); the model planner's tree \
        is its executed steps.",
        termination.max_nodes
    ),
    p!(
        time_limit,
        Termination,
        Float,
        300.0,
        Range::open_closed(0.0, MAX_TIME_LIMIT),
        "s",
        "a week",
        "Wall-time limit; the planner and its propagations stop within one propagation step of it.",
        termination.time_limit
    ),
    p!(
        seed,
        Termination,
        Int,
        0,
        Range::closed(0.0, u64::MAX as f64),
        "",
        "",
        "The seed every random choice derives from (for the model planner, the start's jitter).",
        termination.seed
    ),
    p!(
        threads,
        Termination,
        Int,
        0,
        Range::closed(0.0, 256.0),
        "",
        "0: one per core",
        "Worker threads (0: one per core); the result does not depend on the count.",
        termination.threads
    ),
    p!(
        candidates,
        Rrt,
        Int,
        8,
        Range::closed(1.0, 65_536.0),
        "",
        "",
        "Candidate inputs tried per extension (K); all of them when the set has K or fewer.",
        rrt.candidates
    ),
    p!(
        goal_bias,
        Rrt,
        Float,
        0.3,
        Range::closed(0.0, 1.0),
        "",
        "",
        "Probability of steering toward the goal instead of a uniform sample (the paper: 0.05).",
        rrt.goal_bias
    ),
    p!(
        position_weight,
        Rrt,
        Float,
        1.0,
        Range::open_closed(0.0, 1000.0),
        "",
        "",
        "Weight of one unit of position in the RRT's metric.",
        rrt.position_weight
    ),
    p!(
        heading_weight,
        Rrt,
        Float,
        3.0,
        Range::closed(0.0, 1000.0),
        "",
        "",
        "Weight of the heading embedding (w cos Theta, w sin Theta) in the RRT's metric.",
        rrt.heading_weight
    ),
    p!(
        guided,
        Rrt,
        Int,
        4,
        Range::closed(0.0, 65_535.0),
        "",
        "0, or less than candidates",
        "Candidates chosen by the learned input model instead of at random (0: all random, as the paper).",
        rrt.guided
    ),
    p!(
        keep_all,
        Rrt,
        Bool,
        true,
        "Add every valid candidate to the tree, not only the one ending nearest the target.",
        rrt.keep_all
    ),
    p!(
        dynamic_domain,
        Rrt,
        Float,
        3.0,
        Range::closed(0.0, 1_000_000.0),
        "",
        "0: off",
        "Dynamic-domain radius in key units (Yershova et al., 2005).",
        rrt.dynamic_domain
    ),
    p!(
        connect,
        Rrt,
        Int,
        5,
        Range::closed(0.0, 10_000.0),
        "",
        "0: off",
        "Greedy extensions of a new vertex toward the same target while each ends nearer (RRT-Connect's).",
        rrt.connect
    ),
    p!(
        weight,
        Model,
        Float,
        8.0,
        Range::closed(1.0, 100.0),
        "",
        "",
        "Weight of weighted A* (f = g + weight h); 1 is plain A*.",
        model.weight
    ),
    p!(
        margin,
        Model,
        Float,
        0.3,
        Range::closed(0.0, 10.0),
        "u",
        "",
        "Clearance kept from walls on top of each step's own spread.",
        model.margin
    ),
    p!(
        replan_distance,
        Model,
        Float,
        0.3,
        Range::open_closed(0.0, 100.0),
        "u",
        "",
        "Repair when an executed step ends farther than this (plus its spread) from the plan.",
        model.replan_distance
    ),
    p!(
        replan_heading_deg,
        Model,
        Float,
        10.0,
        Range::open_closed(0.0, 180.0),
        "deg",
        "",
        "Repair when an executed step's heading differs by more than this (plus its spread) from the plan.",
        model.replan_heading_deg
    ),
    p!(
        max_expansions,
        Model,
        Int,
        50_000,
        Range::closed(1.0, MAX_COUNT),
        "",
        "",
        "The most lattice states one search expands.",
        model.max_expansions
    ),
    p!(
        cell,
        Model,
        Float,
        0.25,
        Range::open_closed(0.0, 100.0),
        "u",
        "",
        "Lattice cell across the plane, in which states merge (also the heuristic grid's cell); scale it with \
         the robot. Coarser cells lost the gaps of the shipped problems (fig12, the tunnel).",
        model.cell
    ),
    p!(
        heading_cell_deg,
        Model,
        Float,
        10.0,
        Range::open_closed(0.0, 180.0),
        "deg",
        "",
        "Lattice cell of heading.",
        model.heading_cell_deg
    ),
    p!(
        goal_shrink,
        Model,
        Float,
        0.6,
        Range::open_closed(0.0, 1.0),
        "",
        "",
        "The share of the goal's tolerances the search aims at, so that the execution, which drifts from the \
         model, still ends inside them.",
        model.goal_shrink
    ),
    p!(
        switch_cost,
        Model,
        Float,
        1.0,
        Range::closed(0.0, 100.0),
        "",
        "",
        "What a step that switches input costs on top of itself, in steps (holding a gait is what a model \
         predicts well, so the search switches only where it pays).",
        model.switch_cost
    ),
    p!(
        max_unreached,
        Model,
        Int,
        4,
        Range::closed(0.0, 1000.0),
        "",
        "",
        "Searches in a row that may end short of the goal before the planner heads for a waypoint (and, where \
         none can be reached, gives up).",
        model.max_unreached
    ),
    p!(
        max_escapes,
        Model,
        Int,
        16,
        Range::closed(0.0, 100_000.0),
        "",
        "",
        "Steps discarded in a row whose following searches do not count toward max_unreached (a discarded step \
         is banned where it started, so the next search has one way fewer).",
        model.max_escapes
    ),
    p!(
        waypoint_ahead,
        Model,
        Float,
        5.0,
        Range::open_closed(0.0, 1000.0),
        "u",
        "",
        "How far ahead along the heuristic grid's way to the goal a waypoint is put (half as far where that \
         cannot be reached).",
        model.waypoint_ahead
    ),
    p!(
        waypoint_tolerance,
        Model,
        Float,
        1.0,
        Range::open_closed(0.0, 100.0),
        "u",
        "",
        "How close the robot must come to a waypoint.",
        model.waypoint_tolerance
    ),
    p!(
        route_clearance,
        Model,
        Float,
        2.0,
        Range::closed(0.0, 100.0),
        "u",
        "",
        "How far from walls the way to the waypoints keeps where the field leaves room (about the robot's half \
         length, so that a waypoint is a place the robot fits).",
        model.route_clearance
    ),
    p!(
        stuck_steps,
        Model,
        Int,
        80,
        Range::closed(1.0, MAX_COUNT),
        "",
        "",
        "Stop as stuck after this many executed steps without progress toward the goal (the best distance along \
         the way improved by 0.5 u, or the heading by 10 deg within the position tolerance).",
        model.stuck_steps
    ),
    p!(
        stuck_seconds,
        Model,
        Float,
        30.0,
        Range::open_closed(0.0, MAX_TIME_LIMIT),
        "s",
        "",
        "Stop as stuck after this long without progress toward the goal (as for stuck_steps).",
        model.stuck_seconds
    ),
];
