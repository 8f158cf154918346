//! Stances and heights: a positive leg offset curls the legs toward the ground.

use crate::common::*;
use mtran_core::prelude::*;
use mtran_sim::RolloutOptions;

#[test]
fn legged_offsets_lift_the_body_core_onto_four_leg_tips() {
    let flat = sim().rollout(settled(), &sim().robot().hold_params(), 1.0, &RolloutOptions::default()).unwrap();
    let flat_h = flat.max_height;
    assert!((flat_h - 1.0).abs() < 0.05, "flat pose is one block high, measured {flat_h}");
    let stance = CoherentParams::new([0.0; 6], [0.0, 10.0, 20.0, 40.0, -90.0, 90.0], [0.0; 5], 180.0).unwrap();
    let r = sim().rollout(settled(), &stance, 3.0, &RolloutOptions::default()).unwrap();
    assert!(r.is_valid());
    let f = r.frames.last().unwrap();
    // Blocks are numbered module * 2 + block; module order of nine_module.ron:
    // M1, LF1, LF2, LB1, LB2, RF1, RF2, RB1, RB2. Tips are the B blocks of the outer modules.
    let tips = [5, 9, 13, 17];
    let core = [0, 1, 2, 6, 10, 14];
    for t in tips {
        for c in core {
            assert!(f.blocks[t][2] + 0.5 < f.blocks[c][2], "tip {t} below core block {c}: {:?}", f.blocks[t]);
        }
    }
    let rest_top = core.iter().map(|&c| f.blocks[c][2]).fold(0.0, f64::max) + 0.5;
    assert!(rest_top > 1.5, "the legged stance stands the core up, top at {rest_top} u");
    println!("heights (u): flat {flat_h:.2}, legged stance at rest: core top {rest_top:.2}");
}
