//! Benchmark sweeps: scenarios x planner configurations x seeds ([`BenchSpec`]), each run
//! with its limits, in parallel across cores, resumable; written as OMPL's benchmark log (one
//! file per scenario, `ompl.rs`), a tidy CSV and a Markdown summary (`table.rs`).
//!
//! A run is one [`System::run`] of one scenario with one planner configuration and one seed;
//! its outcome is a [`RunRecord`], saved as JSON under `runs/` as soon as it finishes, so an
//! interrupted sweep picks up where it stopped. Every column of a record but the timings is
//! the same whatever ran it (threads, processes, machines), since every run is seeded and
//! independent of the thread count.

mod ompl;
mod spec;
mod table;

use mtran_rrt::{PlannerSettings, Value};
pub use ompl::{OMPL_RUN_PROPERTIES, ompl_log};
pub use spec::{BenchSpec, PlannerConfig, RunKey, Seeds};
pub use table::{csv, summary_markdown};

use crate::{Overrides, ScenarioError, Start, System};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// What one run of a sweep measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The scenario's name.
    pub scenario: String,
    /// The planner configuration's name.
    pub planner: String,
    /// The seed.
    pub seed: u64,
    /// Solved: an exact solution whose replay reached the goal touching nothing.
    pub solved: bool,
    /// The planner's status (`exact`, `approximate`, `timeout`, ...).
    pub status: String,
    /// Which limit stopped it (`Solved`, `Time`, `Rollouts`, ...), if any.
    pub stop: Option<String>,
    /// Distance from the path's end to the goal, u (0 when solved).
    pub goal_distance: f64,
    /// Planning time, s (the replay not included).
    pub time: f64,
    /// Wall time of the run (planning and replay), s.
    pub wall_time: f64,
    /// Time spent in physics rollouts while planning, s.
    pub propagation_time: f64,
    /// Planner iterations.
    pub iterations: usize,
    /// Physics rollouts made to plan.
    pub rollouts: usize,
    /// States in the planner's graph (tree vertices; for the model planner the executed
    /// states).
    pub graph_states: usize,
    /// Steps of the returned path.
    pub path_steps: usize,
    /// Length of Module 1's path over the ground through the path's states, u.
    pub solution_length: f64,
    /// Whether the replay of the path confirms it ([`crate::Replay::confirms`]: run to its
    /// end, in the goal, touching nothing).
    pub replay_confirmed: bool,
    /// Changes of shape in the plan kept ([`crate::reshape`]; 0 for a scenario that allows
    /// none).
    #[serde(default)]
    pub reconfigurations: usize,
    /// Bonds made and released by those changes.
    #[serde(default)]
    pub bond_changes: usize,
}

impl RunRecord {
    /// The record of a run whose start (moved by its seed) touches an obstacle or leaves the
    /// bounds: status `invalid_start`, nothing planned, `goal_distance` from the scenario's
    /// start.
    pub fn unstarted(scenario: String, planner: String, seed: u64, goal_distance: f64) -> Self {
        RunRecord {
            scenario,
            planner,
            seed,
            solved: false,
            status: "invalid_start".into(),
            stop: None,
            goal_distance,
            time: 0.0,
            wall_time: 0.0,
            propagation_time: 0.0,
            iterations: 0,
            rollouts: 0,
            graph_states: 0,
            path_steps: 0,
            solution_length: 0.0,
            replay_confirmed: false,
            reconfigurations: 0,
            bond_changes: 0,
        }
    }

    /// The record with its timings zeroed: what must agree between executors.
    pub fn without_timings(&self) -> Self {
        Self { time: 0.0, wall_time: 0.0, propagation_time: 0.0, ..self.clone() }
    }
}

/// What run `key` of `spec` plans with: the system of its scenario configured by its planner
/// configuration, the overrides of the sweep with the run's seed, its threads and `cancel`,
/// and the settings they make.
pub fn run_setup(
    spec: &BenchSpec,
    key: &RunKey,
    cancel: Option<Arc<AtomicBool>>,
) -> Result<(System, Overrides, PlannerSettings), ScenarioError> {
    let scenario = spec.scenario(key.scenario)?;
    let system = System::new(spec.configured(scenario, &spec.planners[key.planner]))?;
    let mut settings = spec.settings.clone();
    settings.extend([("seed", Value::Int(key.seed)), ("threads", Value::Int(spec.threads_per_run as u64))]);
    let overrides = Overrides { settings, cancel, ..Default::default() };
    let settings = system.settings(&overrides)?;
    Ok((system, overrides, settings))
}

/// Runs one run of `spec` (scenario, planner, seed of `key`) with its limits, single-threaded
/// unless the spec says otherwise; `cancel` stops it (the run then returns
/// [`ScenarioError`]-free but marked by its `stop`).
pub fn run_one(spec: &BenchSpec, key: &RunKey, cancel: Option<Arc<AtomicBool>>) -> Result<RunRecord, ScenarioError> {
    let config = &spec.planners[key.planner];
    if config.external {
        return Err(ScenarioError::Bench(format!(
            "planner {:?} is external: its runs come from elsewhere",
            config.name
        )));
    }
    let configured = spec.configured(spec.scenario(key.scenario)?, config);
    if configured.reconfigure {
        return run_reshaping(spec, key, &configured, cancel);
    }
    let (system, overrides, settings) = run_setup(spec, key, cancel)?;
    let start = match system.start(Start::Seeded(&settings)) {
        Ok(s) => s,
        // The seed's start touches an obstacle (or leaves the bounds): a run that cannot
        // start is a run not solved, not the end of the sweep.
        Err(ScenarioError::BadStart { .. }) => {
            let (x, y, _) = system.scenario.start;
            let distance = system.goal.errors(x, y, 0.0).0;
            return Ok(RunRecord::unstarted(system.scenario.name.clone(), config.name.clone(), key.seed, distance));
        }
        Err(e) => return Err(e),
    };
    let run = system.run(start, &overrides, &mut |_| {})?;
    Ok(record_of(&system, &run, &config.name, key.seed))
}

/// The record of one plain run.
fn record_of(system: &System, run: &crate::PlanRun, planner: &str, seed: u64) -> RunRecord {
    let s = &run.solution;
    let end = s.path.last().map_or([run.start.pose.x, run.start.pose.y], |&v| {
        let p = run.data.vertices[v].state.pose;
        [p.x, p.y]
    });
    let goal = system.goal;
    RunRecord {
        scenario: system.scenario.name.clone(),
        planner: planner.to_string(),
        seed,
        solved: run.solved(),
        status: s.status.name().to_string(),
        stop: s.stop.map(|x| format!("{x:?}")),
        goal_distance: if run.solved() { 0.0 } else { goal.errors(end[0], end[1], 0.0).0 },
        time: s.elapsed.as_secs_f64(),
        wall_time: run.wall_seconds,
        propagation_time: s.propagation_time.as_secs_f64(),
        iterations: s.iterations,
        rollouts: s.rollouts,
        graph_states: run.data.vertices.len(),
        path_steps: run.path_inputs().len(),
        solution_length: path_length(run),
        replay_confirmed: run.replay.confirms(),
        reconfigurations: 0,
        bond_changes: 0,
    }
}

/// Length of Module 1's path over the ground through the path's states, u.
fn path_length(run: &crate::PlanRun) -> f64 {
    let poses: Vec<[f64; 2]> = run
        .solution
        .path
        .iter()
        .map(|&v| {
            let p = run.data.vertices[v].state.pose;
            [p.x, p.y]
        })
        .collect();
    poses.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum()
}

/// A run of a scenario that allows changes of shape: [`crate::reshape::plan_changing_shape`],
/// the plan kept recorded (both legs' counts and times added up, the change's motions'
/// rollouts not counted as planning rollouts; `reconfigurations` and `bond_changes` set).
fn run_reshaping(
    spec: &BenchSpec,
    key: &RunKey,
    scenario: &crate::Scenario,
    cancel: Option<Arc<AtomicBool>>,
) -> Result<RunRecord, ScenarioError> {
    use crate::reshape::{Chosen, plan_changing_shape};
    let t0 = std::time::Instant::now();
    let mut settings = spec.settings.clone();
    settings.extend([("seed", Value::Int(key.seed)), ("threads", Value::Int(spec.threads_per_run as u64))]);
    let overrides = Overrides { settings, cancel, ..Default::default() };
    let tried = match plan_changing_shape(scenario, &overrides) {
        Ok(t) => t,
        // As for a plain run: a start the seed moves into an obstacle is a run not solved.
        Err(ScenarioError::BadStart { .. }) => {
            let (x, y, _) = scenario.start;
            let distance = scenario.goal.region().errors(x, y, 0.0).0;
            let name = spec.planners[key.planner].name.clone();
            return Ok(RunRecord::unstarted(scenario.name.clone(), name, key.seed, distance));
        }
        Err(e) => return Err(e),
    };
    let planner = &spec.planners[key.planner].name;
    let chosen = tried.chosen().or_else(|| tried.alone.as_ref().ok().map(|_| Chosen::Alone));
    let p = match chosen {
        Some(Chosen::Change(k)) => tried.changes[k].2.as_ref().map_err(|e| ScenarioError::Bench(e.why.clone()))?,
        Some(Chosen::Alone) => {
            let l = tried.alone.as_ref().map_err(|e| ScenarioError::Bench(e.clone()))?;
            return Ok(record_of(&l.system, &l.run, planner, key.seed));
        }
        None => {
            let (x, y, _) = scenario.start;
            let distance = scenario.goal.region().errors(x, y, 0.0).0;
            let mut r = RunRecord::unstarted(scenario.name.clone(), planner.clone(), key.seed, distance);
            r.status = "no_plan".into();
            r.wall_time = t0.elapsed().as_secs_f64();
            return Ok(r);
        }
    };
    let mut r = record_of(&p.after.system, &p.after.run, planner, key.seed);
    r.scenario = scenario.name.clone();
    if let Some(b) = &p.before {
        let s = &b.run.solution;
        r.time += s.elapsed.as_secs_f64();
        r.propagation_time += s.propagation_time.as_secs_f64();
        r.iterations += s.iterations;
        r.rollouts += s.rollouts;
        r.graph_states += b.run.data.vertices.len();
        r.path_steps += b.run.path_inputs().len();
        r.solution_length += path_length(&b.run);
    }
    r.time += p.change.search_seconds;
    r.wall_time = t0.elapsed().as_secs_f64();
    r.reconfigurations = 1;
    r.bond_changes = p.change.bond_changes();
    Ok(r)
}

/// Where a finished run's record is kept under the sweep's output folder `out`.
pub fn record_path(out: &Path, spec: &BenchSpec, key: &RunKey) -> PathBuf {
    let scenario = spec.scenario_label(key.scenario);
    out.join("runs").join(format!("{scenario}__{}__seed{}.json", spec.planners[key.planner].name, key.seed))
}

/// A saved run: its record and what it was run with.
#[derive(Serialize, Deserialize)]
struct Saved {
    /// [`run_fingerprint`] of the run when it ran.
    fingerprint: String,
    record: RunRecord,
}

/// What a run's outcome depends on besides its seed: the scenario file's text, the planner
/// configuration, the limits and the threads per run, hashed (FNV-1a). A saved run whose
/// fingerprint differs from the sweep's now is stale and runs again.
/// (A robot description or a motion model in a file of its own is not in it: rerun with
/// `--fresh` after changing one.)
pub fn run_fingerprint(spec: &BenchSpec, key: &RunKey) -> String {
    let scenario = std::fs::read(spec.base.join(&spec.scenarios[key.scenario])).unwrap_or_default();
    let what = serde_json::json!({
        "planner": spec.planners[key.planner],
        "time_limit": spec.time_limit(),
        "max_iterations": spec.count("max_iterations"),
        "max_rollouts": spec.count("max_rollouts"),
        "threads_per_run": spec.threads_per_run,
        "version": env!("CARGO_PKG_VERSION"),
    });
    let mut h = fnv::FnvHasher::default();
    std::hash::Hasher::write(&mut h, &scenario);
    std::hash::Hasher::write(&mut h, what.to_string().as_bytes());
    format!("{:016x}", std::hash::Hasher::finish(&h))
}

/// The records already in `out` for the runs of `spec`, in run order (`None`: not run yet,
/// unreadable, or run with other settings or another scenario file: then it runs again).
pub fn finished(out: &Path, spec: &BenchSpec) -> Vec<Option<RunRecord>> {
    spec.runs()
        .iter()
        .map(|k| {
            let text = std::fs::read_to_string(record_path(out, spec, k)).ok()?;
            let saved: Saved = serde_json::from_str(&text).ok()?;
            (saved.fingerprint == run_fingerprint(spec, k)).then_some(saved.record)
        })
        .collect()
}

/// Removes the saved runs of `spec` in `out` that its own planners make (`bench --fresh`);
/// those of external planners stay, since `bench` cannot make them again.
pub fn forget(out: &Path, spec: &BenchSpec) -> std::io::Result<()> {
    for k in spec.runs() {
        if !spec.planners[k.planner].external {
            match std::fs::remove_file(record_path(out, spec, &k)) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
                _ => {}
            }
        }
    }
    Ok(())
}

/// Saves a record with the run's fingerprint (atomically: a half-written file is never read
/// as finished).
pub fn save_record(out: &Path, spec: &BenchSpec, key: &RunKey, record: &RunRecord) -> std::io::Result<()> {
    let path = record_path(out, spec, key);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension("json.tmp");
    let saved = Saved { fingerprint: run_fingerprint(spec, key), record: record.clone() };
    std::fs::write(&tmp, serde_json::to_string_pretty(&saved).map_err(std::io::Error::other)?)?;
    std::fs::rename(tmp, path)
}

/// Writes the sweep's results into `out`: `<scenario>.log` (OMPL's benchmark log) per
/// scenario, `runs.csv` (one row per run) and `summary.md`. `records` are in run order;
/// `total_seconds` is the wall time the sweep took. Runs without a record are left out.
pub fn write_results(
    out: &Path,
    spec: &BenchSpec,
    records: &[Option<RunRecord>],
    total_seconds: f64,
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)?;
    let done: Vec<&RunRecord> = records.iter().flatten().collect();
    let mut written = Vec::new();
    for (i, _) in spec.scenarios.iter().enumerate() {
        let label = spec.scenario_label(i);
        let (name, limit) = match spec.scenario(i) {
            Ok(s) => (s.name, s.planner.termination.time_limit),
            Err(_) => (label.clone(), 0.0),
        };
        let rows: Vec<&RunRecord> = done.iter().copied().filter(|r| r.scenario == name).collect();
        let path = out.join(format!("{label}.log"));
        std::fs::write(&path, ompl_log(spec, &name, limit, &rows, total_seconds))?;
        written.push(path);
    }
    let path = out.join("runs.csv");
    std::fs::write(&path, csv(&done))?;
    written.push(path);
    let path = out.join("summary.md");
    std::fs::write(&path, summary_markdown(spec, &done))?;
    written.push(path);
    Ok(written)
}
