//! Command-line or caller overrides of a scenario's planner settings.

use mtran_rrt::PlannerSettings;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Command-line or caller overrides of a scenario's planner settings. They are applied with
/// [`Overrides::apply`] and the result is checked once, by [`PlannerSettings::validate`]
/// (see [`crate::System::settings`]).
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Seed.
    pub seed: Option<u64>,
    /// Threads.
    pub threads: Option<usize>,
    /// Time limit, s.
    pub time_limit: Option<f64>,
    /// Iteration limit.
    pub max_iterations: Option<usize>,
    /// Physics rollout budget.
    pub max_rollouts: Option<usize>,
    /// Stops the search when set.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Stops the replay of the path when set (`None`: the replay runs to its end). The `plan`
    /// command sets `cancel` at the first Ctrl-C and this at the second.
    pub cancel_replay: Option<Arc<AtomicBool>>,
    /// Where the model planner looks for (and saves) motion models other than the built-in
    /// one: `<dir>/<key>.mtm` (default `models`).
    pub model_dir: Option<std::path::PathBuf>,
    /// Whether the model planner may build a missing motion model (default: no, an error
    /// says how to build it).
    pub build_model: bool,
}

impl Overrides {
    /// `settings` with every given override in place (not yet checked).
    pub fn apply(&self, settings: &PlannerSettings) -> PlannerSettings {
        PlannerSettings {
            seed: self.seed.unwrap_or(settings.seed),
            threads: self.threads.unwrap_or(settings.threads),
            time_limit: self.time_limit.unwrap_or(settings.time_limit),
            max_iterations: self.max_iterations.unwrap_or(settings.max_iterations),
            max_rollouts: self.max_rollouts.unwrap_or(settings.max_rollouts),
            ..*settings
        }
    }
}
