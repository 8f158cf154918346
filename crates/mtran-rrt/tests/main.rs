//! The integration tests of `mtran-rrt`, one test binary (each file a module, `unicycle/` the
//! unicycle problem they share).

mod input_model;
mod nearest;
mod planner;
mod unicycle;
mod unicycle_model;
