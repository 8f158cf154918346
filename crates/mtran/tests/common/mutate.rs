//! Mutations of RON text for fuzzing the readers: tokens that make RON interesting, edits
//! applied at character boundaries, and the numbers of a text (to replace by extreme values).
//! Shared by the property tests (`tests/fuzz.rs`) and the long-running fuzzer
//! (`examples/fuzz.rs`).
#![allow(dead_code)]

use std::ops::Range;

/// Brackets, separators, extreme and bad numbers, names of the schema's enums and
/// parameters (right and wrong), and characters that trip readers.
pub const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "1e-9",
    "-0",
    "0",
    "-1",
    "1",
    "1e9",
    "18446744073709551616",
    "A",
    "B",
    "End",
    "SidePlus",
    "Top",
    "alpha1",
    "beta6",
    "phi5",
    "phi0",
    "beta7",
    "omega",
    "Some(",
    "None",
    "Tied",
    "Union",
    "name",
    "Builtin(\"ten_module\")",
    "File(\"nope.ron\")",
    "planner",
    "bogus",
    "threads",
    "candidates",
    "\u{feff}",
    "\u{0}",
];

/// Values every number of a shipped file is replaced by, one at a time.
pub const EXTREMES: &[&str] =
    &["NaN", "inf", "-inf", "1e308", "-1e308", "0", "-5", "1e-320", "1e-9", "1e9", "100000000"];

/// One edit: where (a fraction of the text's length), how many bytes to delete, what to insert.
pub type Edit = (f64, usize, String);

/// `text` with the edits applied in order, positions snapped to character boundaries.
pub fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut t = text.to_string();
    for (at, delete, insert) in edits {
        let mut i = ((t.len() as f64) * at.clamp(0.0, 1.0)) as usize;
        while !t.is_char_boundary(i) {
            i -= 1;
        }
        let mut j = (i + delete).min(t.len());
        while !t.is_char_boundary(j) {
            j += 1;
        }
        t.replace_range(i..j, insert);
    }
    t
}

/// The byte ranges of the numbers in `text` (a leading minus included).
pub fn numbers(text: &str) -> Vec<Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut e = i;
            while e < b.len() && (b[e].is_ascii_digit() || b[e] == b'.' || b[e] == b'e') {
                e += 1;
            }
            out.push(s..e);
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

/// `text` with the number at `range` replaced by `value`.
pub fn replace(text: &str, range: &Range<usize>, value: &str) -> String {
    let mut t = text.to_string();
    t.replace_range(range.clone(), value);
    t
}
