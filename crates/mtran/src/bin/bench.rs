//! `bench`: run a sweep of scenarios x planner configurations x seeds, in parallel, and write
//! OMPL's benchmark log per scenario, a tidy CSV and a Markdown summary.
//!
//! ```text
//! cargo run --release --bin bench -- benches/sweeps/fig11_fig12.ron [--out DIR] [--jobs N] [--fresh]
//! ```
//!
//! Each finished run is saved at once under `DIR/runs/`; run the same command again after
//! Ctrl-C (or a crash) and only the missing runs are run. `--fresh` forgets earlier runs
//! (not those of external planners). Exit code 0 when every run it can run finished (runs of
//! external planners not yet supplied are reported and left out of the outputs), 130 when
//! interrupted (the outputs then hold the runs finished so far), 2 on bad input.

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use mtran::bench::{BenchSpec, RunKey, RunRecord, finished, run_one, save_record, write_results};
use mtran::cli::{CtrlC, INTERRUPTED, fail};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Run a benchmark sweep and write OMPL benchmark logs, a CSV and a summary.
#[derive(Parser, Debug)]
#[command(name = "bench", version)]
struct Args {
    /// The sweep file (RON, see `mtran::bench::BenchSpec`).
    spec: PathBuf,
    /// Output folder (default `bench-out/<sweep name>/`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Runs at once (default: the sweep's `jobs`, or one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Forget the runs an earlier invocation finished (those of external planners stay).
    #[arg(long)]
    fresh: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let mut spec = match BenchSpec::load(&args.spec) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    if let Some(j) = args.jobs {
        if !(1..=256).contains(&j) {
            return fail(format!("--jobs {j} must be in 1..=256"));
        }
        spec.jobs = j;
    }
    if let Err(e) = spec.check_scenarios() {
        return fail(e);
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("bench-out").join(&spec.name));
    if args.fresh {
        if let Err(e) = mtran::bench::forget(&out, &spec) {
            return fail(format!("cannot remove the earlier runs in {}: {e}", out.display()));
        }
    }
    let keys = spec.runs();
    let records = Mutex::new(finished(&out, &spec));
    let external = |i: usize| spec.planners[keys[i].planner].external;
    let pending: Vec<usize> =
        (0..keys.len()).filter(|&i| records.lock().expect("lock")[i].is_none() && !external(i)).collect();
    let missing_external =
        (0..keys.len()).filter(|&i| records.lock().expect("lock")[i].is_none() && external(i)).count();
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let jobs = spec.parallel_runs(cores);
    let already = records.lock().expect("lock").iter().flatten().count();
    eprintln!(
        "sweep {}: {} runs ({} scenarios x {} planners x {} seeds), {already} already done, {} to run here; {jobs} at once, {} thread(s) each",
        spec.name,
        keys.len(),
        spec.scenarios.len(),
        spec.planners.len(),
        spec.seeds.count,
        pending.len(),
        spec.threads_per_run
    );
    let cancel = CtrlC::install().cancel;
    let bar = ProgressBar::new((already + pending.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {elapsed_precise} (eta {eta})  {msg}")
            .expect("a valid template"),
    );
    bar.set_position(already as u64);
    bar.reset_eta();
    let t0 = Instant::now();
    if let Err(e) = run_pending(&spec, &keys, &pending, jobs, &out, &records, &cancel, &bar) {
        bar.finish_and_clear();
        return fail(e);
    }
    bar.finish_and_clear();
    let records: Vec<Option<RunRecord>> = records.into_inner().expect("lock");
    let done = records.iter().flatten().count();
    match write_results(&out, &spec, &records, t0.elapsed().as_secs_f64()) {
        Ok(files) => {
            eprintln!("{done}/{} runs in {:.1} s; wrote:", keys.len(), t0.elapsed().as_secs_f64());
            for f in files {
                eprintln!("  {}", f.display());
            }
        }
        Err(e) => return fail(format!("cannot write {}: {e}", out.display())),
    }
    if missing_external > 0 {
        eprintln!(
            "{missing_external} runs of external planners are missing (for OMPL's: python benches/ompl_peers.py {})",
            args.spec.display()
        );
    }
    if done + missing_external < keys.len() {
        eprintln!(
            "interrupted: run the same command again to finish the {} missing runs",
            keys.len() - done - missing_external
        );
        return ExitCode::from(INTERRUPTED);
    }
    ExitCode::SUCCESS
}

/// Runs the `pending` runs of `keys` on `jobs` worker threads, saving each as it finishes
/// and putting it in `records`; stops taking runs on Ctrl-C (`cancel`) or the first error.
#[allow(clippy::too_many_arguments)] // the sweep's own state, passed through
fn run_pending(
    spec: &BenchSpec,
    keys: &[RunKey],
    pending: &[usize],
    jobs: usize,
    out: &Path,
    records: &Mutex<Vec<Option<RunRecord>>>,
    cancel: &Arc<AtomicBool>,
    bar: &ProgressBar,
) -> Result<(), String> {
    let error: Mutex<Option<String>> = Mutex::new(None);
    // `jobs` plain worker threads take the runs in order. (Not a rayon pool: a run's planner
    // has a pool of its own, and a rayon worker waiting on another pool takes more work of
    // its own pool meanwhile, which would run more runs at once than asked.)
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(pending.len()) {
            scope.spawn(|| {
                while let Some(&i) = pending.get(next.fetch_add(1, Ordering::Relaxed)) {
                    if cancel.load(Ordering::Relaxed) || error.lock().expect("lock").is_some() {
                        break;
                    }
                    let key = keys[i];
                    match run_one(spec, &key, Some(cancel.clone())) {
                        // A run cut short by Ctrl-C is incomplete: it is run again next time.
                        Ok(_) if cancel.load(Ordering::Relaxed) => {}
                        Ok(r) => {
                            if let Err(e) = save_record(out, spec, &key, &r) {
                                *error.lock().expect("lock") =
                                    Some(format!("cannot save a run in {}: {e}", out.display()));
                                break;
                            }
                            bar.set_message(format!(
                                "last: {} {} seed {} {}",
                                r.scenario,
                                r.planner,
                                r.seed,
                                if r.solved { "solved" } else { "not solved" }
                            ));
                            records.lock().expect("lock")[i] = Some(r);
                            bar.inc(1);
                        }
                        Err(e) => *error.lock().expect("lock") = Some(e.to_string()),
                    }
                }
            });
        }
    });
    match error.into_inner().expect("lock") {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
