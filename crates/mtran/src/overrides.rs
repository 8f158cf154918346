//! Command-line or caller overrides of a scenario's planner settings.

use mtran_rrt::{PlannerSettings, Value};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Command-line or caller overrides of a scenario's planner settings: any declared parameter
/// ([`mtran_rrt::PARAMS`]) by name, set with [`Overrides::with`] or [`Overrides::set`] (the
/// `plan` flags, Python's keyword arguments and a sweep's overrides all come this way), and
/// what a run needs besides (cancel flags, where models are kept). They are applied with
/// [`Overrides::apply`] and the result is checked once, by [`PlannerSettings::validate`]
/// (see [`crate::System::settings`]).
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Planner parameters by name, in the order given (a later one wins).
    pub settings: Vec<(&'static str, Value)>,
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
    /// Sets the planner parameter `name` to `value`; an error names an unknown parameter or a
    /// value of the wrong type (the range is checked when the settings are:
    /// [`crate::System::settings`]).
    pub fn set(&mut self, name: &str, value: impl Into<Value>) -> Result<(), String> {
        let value = value.into();
        let p = mtran_rrt::settings::param(name).ok_or_else(|| format!("no planner setting is called {name:?}"))?;
        PlannerSettings::default().set(p.name, value)?;
        self.settings.push((p.name, value));
        Ok(())
    }

    /// These overrides with `name` set to `value` (see [`Overrides::set`]).
    pub fn with(mut self, name: &str, value: impl Into<Value>) -> Result<Self, String> {
        self.set(name, value)?;
        Ok(self)
    }

    /// The value given for `name`, if any (the last one).
    pub fn get(&self, name: &str) -> Option<Value> {
        self.settings.iter().rev().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }

    /// `settings` with every given override in place (not yet checked).
    pub fn apply(&self, settings: &PlannerSettings) -> PlannerSettings {
        let mut out = *settings;
        for &(name, v) in &self.settings {
            out.set(name, v).expect("checked when it was given");
        }
        out
    }
}

/// The command-line flag of a planner parameter: `--max-iterations` for `max_iterations`.
pub fn flag_of(name: &str) -> String {
    name.replace('_', "-")
}

/// One `--flag VALUE` per declared planner parameter ([`mtran_rrt::PARAMS`]), for a
/// command's arguments: its doc, range and default in the help.
pub fn planner_args() -> Vec<clap::Arg> {
    mtran_rrt::PARAMS
        .iter()
        .map(|p| {
            let range = p.range_text();
            let default = match p.default {
                mtran_rrt::settings::table::Default::Fixed(v) => format!("default {v}"),
                mtran_rrt::settings::table::Default::Derived(v, from) => format!("default {v}, derived from {from}"),
            };
            let help = if range.is_empty() {
                format!("[{}] {} ({default})", p.section.name(), p.doc)
            } else {
                format!("[{}] {} ({default}; {range})", p.section.name(), p.doc)
            };
            clap::Arg::new(p.name)
                .long(flag_of(p.name).leak() as &'static str)
                .value_name("VALUE")
                .help(help)
                .num_args(1)
                .allow_negative_numbers(true)
        })
        .collect()
}

impl Overrides {
    /// The planner parameters given on a command line built with [`planner_args`]; an error
    /// names a flag whose value is not of its type.
    pub fn from_matches(matches: &clap::ArgMatches) -> Result<Self, String> {
        let mut o = Overrides::default();
        for p in mtran_rrt::PARAMS {
            if let Some(text) = matches.get_one::<String>(p.name) {
                let v = p.parse(text).map_err(|e| format!("--{}: {e}", flag_of(p.name)))?;
                o.set(p.name, v)?;
            }
        }
        Ok(o)
    }
}
