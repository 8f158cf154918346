//! Prints every entry of a shipped motion model: per context and input, the mean motion, its
//! spread and the highest point of each sample (`--evolved` for the evolved set's model, or
//! the path of a model file, such as `crates/mtran/data/caterpillar5_learned.mtm`; `--rects`
//! adds each entry's swept rectangles of block centres).
use mtran::model::MotionModel;

fn main() {
    let evolved = std::env::args().any(|a| a == "--evolved");
    let rects = std::env::args().any(|a| a == "--rects");
    let file = std::env::args().skip(1).find(|a| a.ends_with(".mtm"));
    let m = match file {
        Some(f) => MotionModel::read(std::path::Path::new(&f)).expect("a readable model"),
        None => if evolved { MotionModel::builtin_evolved() } else { MotionModel::builtin() }
            .expect("a readable model")
            .expect("a shipped model"),
    };
    let show = |name: &str, e: &mtran::model::Entry| {
        let p = e.prediction();
        let heights: Vec<String> = e.samples.iter().map(|s| format!("{:.2}", s.max_height)).collect();
        match p {
            Some(p) => println!(
                "{name:28} motion ({:+.2}, {:+.2}, {:+.1}) spread {:.2} u {:.1} deg, heights [{}], valid {:.0}%",
                p.motion[0],
                p.motion[1],
                p.motion[2],
                p.spread,
                p.turn_spread,
                heights.join(", "),
                100.0 * p.valid_fraction
            ),
            None => println!("{name:28} no valid sample, heights [{}]", heights.join(", ")),
        }
        if rects {
            let r: Vec<String> =
                e.rects.iter().map(|r| format!("[{:.2} {:.2} | {:.2} {:.2}]", r[0], r[1], r[2], r[3])).collect();
            println!("{:28} swept (forward min max | left min max) {}", "", r.join(" "));
        }
    };
    for (c, ctx) in m.situations.iter().enumerate() {
        for i in 0..m.inputs {
            show(&format!("{} / {i}", ctx.name), m.entry(c, i));
        }
    }
    for i in 0..m.inputs {
        show(&format!("repeat / {i}"), &m.repeats[i]);
    }
}
