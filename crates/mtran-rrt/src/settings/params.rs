//! The list of every planner setting (the declared table's entries; their types are in
//! [`super::table`]).

use super::PlannerKind;
use super::table::{Default, Param, Range, Section, Type, Value, flag, float, int};

/// The longest `dt`, s: a minute holds one input for dozens of oscillator periods.
const MAX_DT: f64 = 60.0;
/// The highest iteration, rollout, node and expansion limit.
const MAX_COUNT: f64 = 100_000_000.0;
/// The longest time limit, s (a week).
const MAX_TIME_LIMIT: f64 = 604_800.0;

macro_rules! p {
    // The fields every parameter fills the same way.
    (@param $name:ident, $section:ident, $ty:ident, $default:expr, $range:expr, $unit:expr, $note:expr, $doc:expr,
     $get:expr, $set:expr) => {
        Param {
            name: stringify!($name),
            section: Section::$section,
            ty: Type::$ty,
            default: $default,
            range: $range,
            unit: $unit,
            note: $note,
            doc: $doc,
            get: $get,
            set: $set,
        }
    };
    ($name:ident, $section:ident, Int, $default:expr, $range:expr, $unit:expr, $note:expr, $doc:expr, $($path:ident).+) => {
        p!(@param $name, $section, Int, Default::Fixed(Value::Int($default)), Some($range), $unit, $note, $doc,
           |s| Value::Int(s.$($path).+ as u64), |s, v| s.$($path).+ = int(v) as _)
    };
    // A number whose default `$default` asks for a value derived from `$from`.
    ($name:ident, $section:ident, Float, derived($default:expr, $from:expr), $range:expr, $unit:expr, $note:expr,
     $doc:expr, $($path:ident).+) => {
        p!(@param $name, $section, Float, Default::Derived(Value::Float($default), $from), Some($range), $unit,
           $note, $doc, |s| Value::Float(s.$($path).+), |s, v| s.$($path).+ = float(v))
    };
    ($name:ident, $section:ident, Float, $default:expr, $range:expr, $unit:expr, $note:expr, $doc:expr, $($path:ident).+) => {
        p!(@param $name, $section, Float, Default::Fixed(Value::Float($default)), Some($range), $unit, $note, $doc,
           |s| Value::Float(s.$($path).+), |s, v| s.$($path).+ = float(v))
    };
    ($name:ident, $section:ident, Bool, $default:expr, $doc:expr, $($path:ident).+) => {
        p!(@param $name, $section, Bool, Default::Fixed(Value::Bool($default)), None, "", "", $doc,
           |s| Value::Bool(s.$($path).+), |s, v| s.$($path).+ = flag(v))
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
        derived(0.0, "the input set's steps (0)"),
        Range::closed(0.0, 100.0),
        "",
        "0: derived from the input set, its fastest step over the pace of its steps",
        "Weight of weighted A* (f = g + weight h); 1 is plain A*. 0 (the default) derives it from the \
         motion model's steps: the fastest step, at whose pace the heuristic prices the way, over the 75th \
         percentile of the searched steps' lengths, the pace paths keep up (8.2 for table1_evolved, 2.5 for \
         Table I alone).",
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
         model, still ends inside them; where no pose of that share holds the robot with the margin (a long robot \
         whose goal lies near a wall), the least larger share, in tenths, that does.",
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
         is banned where it started, so the next search has one way fewer); past this many refused in a row \
         where it stands, the walk steps back from there as from a dead end (max_backtracks).",
        model.max_escapes
    ),
    p!(
        narrow_margin,
        Model,
        Float,
        0.0,
        Range::closed(0.0, 10.0),
        "u",
        "at least margin: off",
        "The margin a search that ran out short of its target is repeated with, so that a passage narrower than \
         the robot's swept width plus twice margin is still tried; once a search needed it, the rest of the run \
         searches with it (every step is still confirmed in physics).",
        model.narrow_margin
    ),
    p!(
        pose_heuristic,
        Model,
        Bool,
        true,
        "Price the searches toward the goal with a grid over headings too, where a pose is open only where the \
         robot's body (the rectangle every step covers at its start) fits beside the walls: a long robot then \
         lines up with a gap before it reaches it and turns where there is room. Off: the plane grid alone.",
        model.pose_heuristic
    ),
    p!(
        directional,
        Model,
        Bool,
        true,
        "With pose_heuristic: price each way on the grid over headings by how far the model's steps move the \
         robot along it in its own frame (a caterpillar that rolls sideways and barely crawls ahead turns \
         before it goes a way it faces; under an overhead obstacle only the steps that pass under it count). \
         Off: every direction at the pace of the fastest step.",
        model.directional
    ),
    p!(
        max_backtracks,
        Model,
        Int,
        8,
        Range::closed(0.0, 100_000.0),
        "",
        "0: off",
        "Times per run the walk may step back to the executed state before the one where nothing the model \
         trusts leads on, banning there the step that led to it (the path is the tree's branch to the goal, so \
         a dead end costs only the planning time).",
        model.max_backtracks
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
    p!(
        untrusted,
        Model,
        Bool,
        true,
        "Where nothing the model trusts leads on (and no step back is left), plan on with every step valid in all \
         its samples however far they spread (each still executed in physics, its spread kept clear of walls); \
         `counts.untrusted` says how many such steps the path took.",
        model.untrusted
    ),
    p!(
        physics_rollouts,
        Model,
        Int,
        0,
        Range::closed(0.0, MAX_COUNT),
        "",
        "0: off",
        "The most physics rollouts one physics search may spend: where the walk has made no progress for \
         physics_after executed steps or physics_after_seconds, or would stop as stuck or with nothing left to \
         try, a best-first search whose every edge is executed in \
         physics carries the robot from its best state one body length nearer the goal (through an opening that \
         drifting steps of the model do not land square in); once per best state. Off by default: 240 solved 7 \
         more of 26 runs at narrow openings of a tuning set, but 7 fewer of the 204 held-out problems \
         (BENCHMARKS.md).",
        model.physics_rollouts
    ),
    p!(
        untrusted_physics_rollouts,
        Model,
        Int,
        240,
        Range::closed(0.0, MAX_COUNT),
        "",
        "0: off",
        "The physics search's budget (as for physics_rollouts) where physics_rollouts is 0 and fewer than half \
         of the motion model's held steps (each input repeated from where it ends) are trusted: a model that \
         trusts so little leaves the places where its walk stalls to physics. Of the shipped models only \
         caterpillar9's is so (none of its 13 held steps is trusted; every other model trusts 81% or more).",
        model.untrusted_physics_rollouts
    ),
    p!(
        physics_after,
        Model,
        Int,
        12,
        Range::closed(1.0, MAX_COUNT),
        "",
        "",
        "Executed steps without progress toward the goal (as for stuck_steps) after which the walk runs a \
         physics search (physics_rollouts).",
        model.physics_after
    ),
    p!(
        physics_after_seconds,
        Model,
        Float,
        10.0,
        Range::open_closed(0.0, MAX_TIME_LIMIT),
        "s",
        "",
        "Seconds without progress toward the goal after which the walk runs a physics search (as physics_after; \
         searches on the model that find no way count here, not there; like stuck_seconds, it makes a run \
         depend on how fast the machine is).",
        model.physics_after_seconds
    ),
    p!(
        improve_weight,
        Model,
        Float,
        0.0,
        Range::closed(0.0, 100.0),
        "",
        "0: off",
        "Once the walk has reached the goal, the problem is walked again from the start with the searches \
         weighted this (nearer the shortest path on the model, slower to find), where that is below the first \
         walk's weight; the second walk stops as soon as it cannot end in fewer steps, and the shorter of the two \
         exact paths is kept (counts improve_rollouts and improved). Off (0) by default: with 4, the held-out \
         problems' paths were 21 steps against 24 (median) and 1.39x the plain A* path on the model against \
         1.54x, but the median run took 5.9 s against 3.2 s (BENCHMARKS.md).",
        model.improve_weight
    ),
];
