//! The integration tests of `mtran`, one test binary: one link of the whole stack instead of
//! one per file, and one pool of test threads that keeps every core busy to the end (a file
//! of one long test no longer runs alone). Each file is a module; `common/` holds what the
//! tests share with the examples (`examples/fuzz.rs`, `examples/plan_fuzz.rs`).

#[path = "common/glb.rs"]
mod glb;
#[path = "common/mutate.rs"]
mod mutate;
#[path = "common/plan_fuzz.rs"]
mod plan_fuzz_cases;

mod bench;
mod evolved;
mod fig12_clearance;
mod fuzz;
mod generate;
mod goals;
mod learn;
mod limits;
mod mjcf;
mod model;
mod plan_command;
mod plan_fuzz;
mod reconfig;
mod replay_glb;
mod reshape;
mod robots;
mod settings;
