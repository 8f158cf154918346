//! Path quality: for every solved run of a finished `bench` sweep, the executed path's
//! duration against the shortest the motion model itself finds from the same start with
//! plain A* (weight 1, every step costing its duration, the planner's margin from the
//! obstacles, the whole goal region) within a large budget. Prints one line per run and the
//! ratio's median and quartiles over the runs whose reference search finished, and counts
//! the rest. Runs the reference searches `--jobs` at a time.
//!
//! `cargo run --release -p mtran --example path_quality -- SWEEP.ron --out RUNS_DIR
//!     [--planner default] [--expansions 2000000] [--seconds 120] [--jobs 2] [--every 1]`
//!
//! `RUNS_DIR` is the sweep's `bench --out` folder; `--every K` takes every K-th solved run
//! (in the sweep's order) to bound the time.

use mtran::bench::{BenchSpec, finished, run_setup};
use mtran::system::Start;
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::{Duration, Instant};

struct Args {
    sweep: PathBuf,
    out: PathBuf,
    planner: String,
    expansions: usize,
    seconds: f64,
    jobs: usize,
    every: usize,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        sweep: PathBuf::new(),
        out: PathBuf::new(),
        planner: "default".into(),
        expansions: 2_000_000,
        seconds: 120.0,
        jobs: 2,
        every: 1,
    };
    let mut it = std::env::args().skip(1);
    while let Some(x) = it.next() {
        let mut val = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        let num = |name: &str, v: String| v.parse::<f64>().map_err(|_| format!("{name} takes a number, not {v:?}"));
        match x.as_str() {
            "--out" => a.out = val("--out")?.into(),
            "--planner" => a.planner = val("--planner")?,
            "--expansions" => a.expansions = num("--expansions", val("--expansions")?)? as usize,
            "--seconds" => a.seconds = num("--seconds", val("--seconds")?)?,
            "--jobs" => a.jobs = num("--jobs", val("--jobs")?)?.max(1.0) as usize,
            "--every" => a.every = num("--every", val("--every")?)?.max(1.0) as usize,
            s if !s.starts_with("--") && a.sweep.as_os_str().is_empty() => a.sweep = s.into(),
            s => return Err(format!("unknown argument {s:?}")),
        }
    }
    if a.sweep.as_os_str().is_empty() || a.out.as_os_str().is_empty() {
        return Err("usage: path_quality SWEEP.ron --out RUNS_DIR [--planner NAME] [--expansions N] [--seconds S] [--jobs J] [--every K]".into());
    }
    Ok(a)
}

/// One solved run measured: its path's steps and the reference's.
struct Measured {
    label: String,
    steps: usize,
    reference: Option<usize>,
    /// The same search at the planner's own weight and budget (model only, no physics).
    weighted: Option<usize>,
    expansions: usize,
    seconds: f64,
}

fn measure(spec: &BenchSpec, key: &mtran::bench::RunKey, steps: usize, a: &Args) -> Result<Measured, String> {
    let (system, overrides, settings) = run_setup(spec, key, None).map_err(|e| e.to_string())?;
    let start = system.start(Start::Seeded(&settings)).map_err(|e| e.to_string())?;
    let model = system.motion_model(&overrides, None, &|_| {}).map_err(|e| e.to_string())?;
    let planner = system.model_planner(model, settings).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    let limit = Duration::from_secs_f64(a.seconds);
    let r = planner.model_path(start.pose.array(), 1.0, a.expansions, &|| t0.elapsed() > limit);
    let own = planner.model_path(start.pose.array(), planner.weight(), settings.model.max_expansions, &|| false);
    Ok(Measured {
        label: format!("{} seed {}", system.scenario.name, key.seed),
        steps,
        reference: r.reached.then_some(r.steps),
        weighted: own.reached.then_some(own.steps),
        expansions: r.expansions,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let spec = match BenchSpec::load(&a.sweep) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let records = finished(&a.out, &spec);
    let solved: Vec<_> = spec
        .runs()
        .into_iter()
        .zip(records)
        .filter_map(|(k, r)| r.filter(|r| r.solved && r.planner == a.planner).map(|r| (k, r.path_steps)))
        .step_by(a.every)
        .collect();
    eprintln!(
        "{} solved runs of planner {:?}; reference: plain A* on the model, {} expansions or {} s per search",
        solved.len(),
        a.planner,
        a.expansions,
        a.seconds
    );
    let pool = rayon::ThreadPoolBuilder::new().num_threads(a.jobs).build().expect("a thread pool");
    let measured: Vec<Result<Measured, String>> =
        pool.install(|| solved.par_iter().map(|(k, steps)| measure(&spec, k, *steps, &a)).collect());
    let mut ratios = Vec::new();
    let mut unfinished = 0;
    println!("run,path_steps,reference_steps,ratio,weighted_steps,expansions,seconds");
    for m in &measured {
        match m {
            Ok(m) => {
                let ratio = m.reference.map(|r| m.steps as f64 / r.max(1) as f64);
                match ratio {
                    Some(x) => ratios.push(x),
                    None => unfinished += 1,
                }
                let show = |v: Option<String>| v.unwrap_or_default();
                println!(
                    "{},{},{},{},{},{},{:.1}",
                    m.label,
                    m.steps,
                    show(m.reference.map(|r| r.to_string())),
                    show(ratio.map(|x| format!("{x:.2}"))),
                    show(m.weighted.map(|r| r.to_string())),
                    m.expansions,
                    m.seconds
                );
            }
            Err(e) => eprintln!("error: {e}"),
        }
    }
    ratios.sort_by(f64::total_cmp);
    if ratios.is_empty() {
        println!("no reference search finished ({unfinished} ran out)");
        return;
    }
    println!(
        "path duration / plain A* on the model: median {:.2}, quartiles {:.2}-{:.2}, max {:.2}, over {} runs; {} runs whose reference search ran out of its budget",
        quantile(&ratios, 0.5),
        quantile(&ratios, 0.25),
        quantile(&ratios, 0.75),
        ratios[ratios.len() - 1],
        ratios.len(),
        unfinished
    );
}
