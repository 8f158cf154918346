//! Plans that change shape: locomotion in one structure, a change of shape in physics
//! ([`change_shape`]), locomotion in the next.

mod change;
mod plan;
mod report;
mod switch;

pub use change::{
    ASSEMBLE_HOLD_S, ASSEMBLE_SPEED_DEG_S, Change, ChangeError, Unfinished, assembled_path, change_shape,
    change_shape_keeping,
};
pub use plan::{Chosen, Failed, Leg, ReshapeError, Reshaped, Tried, plan_changing_shape, plan_reshaped};
pub use switch::{
    SWEEP_MARGIN, SWITCH_HEADING_TOLERANCE_DEG, SWITCH_POSITION_TOLERANCE, Sweep, Switch, route_discs, sweep_of,
    switches,
};
