//! Plans that change shape: locomotion in one structure, a change of shape in physics
//! ([`change_shape`]), locomotion in the next.

mod change;

pub use change::{ASSEMBLE_HOLD_S, ASSEMBLE_SPEED_DEG_S, Change, ChangeError, assembled_path, change_shape};
