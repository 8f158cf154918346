//! Input sets: the discrete sets of [`CoherentParams`] the planner chooses from, as data.
//!
//! A set is a product of named axes. An axis either sets one parameter or a *tied group* of
//! parameters together from a list of value rows ([`Choices::Tied`]; a row of one value sets
//! every parameter of the group to it), or is a union of alternative products
//! ([`Choices::Union`], for patterns such as the paper's two kinds of phase settings). Every
//! member must set each parameter of its robot's [`ParamSpace`] exactly once: the set's names
//! make its space (`alpha1..n` with no gap, and so on), and [`InputSet::for_space`] checks it
//! against the robot it is used with.
//!
//! # Example
//! ```
//! use mtran_core::input_set::InputSet;
//! let set = InputSet::table1();
//! assert_eq!(set.len(), 2160);
//! let picks = set.sample(8, 42);
//! assert_eq!(picks.len(), 8);
//! assert_eq!(picks, set.sample(8, 42));
//! let params = set.get(picks[0]).unwrap();
//! assert!(params.omega() >= 140.0);
//! ```

use crate::params::{CoherentParams, ParamName, ParamSpace};
use crate::source::{SourceError, from_ron_file, from_ron_str};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// The values one axis can take.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Choices {
    /// A parameter or tied group and its value rows (degrees, degrees per second).
    Tied {
        /// The parameters set together.
        params: Vec<ParamName>,
        /// One row per choice: one value for all, or one per parameter.
        values: Vec<Vec<f64>>,
    },
    /// Alternative products; the axis's choices are all members of each, in order.
    Union(Vec<InputSetDesc>),
}

/// One named axis of a product.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// A name for messages.
    pub name: String,
    /// Its choices.
    pub choices: Choices,
}

/// The serialisable form of an input set: a product of axes. Validate with [`InputSet::new`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "InputSet", deny_unknown_fields)]
pub struct InputSetDesc {
    /// The axes; the last varies fastest in [`InputSet::get`]'s order.
    pub axes: Vec<Axis>,
}

/// Why an input set is not valid.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputSetError {
    /// The file could not be read or parsed.
    #[error(transparent)]
    Source(#[from] SourceError),
    /// An axis has no choices, so the set is empty.
    #[error("axis `{axis}` has no choices: the input set would be empty")]
    EmptyAxis {
        /// The axis.
        axis: String,
    },
    /// A value row of the wrong length.
    #[error("axis `{axis}`, row {row}: {got} values for {expected} parameters (give 1 or {expected})")]
    RowLength {
        /// The axis.
        axis: String,
        /// The row.
        row: usize,
        /// Parameters in the group.
        expected: usize,
        /// Values in the row.
        got: usize,
    },
    /// More inputs than a planner can enumerate.
    #[error("the input set has {len} inputs; at most {max} are allowed")]
    TooLarge {
        /// Inputs in the set (saturated at `usize::MAX`).
        len: usize,
        /// The most allowed, [`MAX_INPUTS`].
        max: usize,
    },
    /// A value that is NaN or infinite.
    #[error("axis `{axis}`, row {row}: a value is not a finite number")]
    NotFinite {
        /// The axis.
        axis: String,
        /// The row.
        row: usize,
    },
    /// A parameter set by two axes of one product.
    #[error("parameter {param} is set by axis `{axis}` and by an earlier axis")]
    SetTwice {
        /// The parameter.
        param: ParamName,
        /// The second axis setting it.
        axis: String,
    },
    /// A parameter no axis sets.
    #[error("no axis sets parameter {param}")]
    NotSet {
        /// The parameter.
        param: ParamName,
    },
    /// The set's parameters are not the robot's.
    #[error("{}", wrong_robot(robot, missing, extra))]
    WrongRobot {
        /// The robot's name.
        robot: String,
        /// Parameters of the robot the set does not set.
        missing: Vec<ParamName>,
        /// Parameters the set sets that the robot does not have.
        extra: Vec<ParamName>,
    },
    /// More groups or phases than a parameter space may have.
    #[error("the input set sets {param}: {why}")]
    Space {
        /// The parameter past the limit.
        param: ParamName,
        /// Why.
        why: String,
    },
    /// The alternatives of a union set different parameters.
    #[error("axis `{axis}`: alternative {alternative} sets other parameters than alternative 0")]
    AlternativesDiffer {
        /// The axis.
        axis: String,
        /// The alternative.
        alternative: usize,
    },
}

fn wrong_robot(robot: &str, missing: &[ParamName], extra: &[ParamName]) -> String {
    let list = |v: &[ParamName]| v.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ");
    let mut parts = Vec::new();
    if !extra.is_empty() {
        parts.push(format!("sets {} that robot `{robot}` does not have", list(extra)));
    }
    if !missing.is_empty() {
        parts.push(format!("does not set {} of robot `{robot}`", list(missing)));
    }
    format!("the input set {}", parts.join(" and "))
}

/// The space a set of parameter names makes: each kind numbered from 1 with no gap (a gap is
/// the first name missing), the stance every offset group.
fn space_of(names: &[ParamName]) -> Result<ParamSpace, InputSetError> {
    let count = |kind: fn(u8) -> ParamName| (1..=u8::MAX).take_while(|&n| names.contains(&kind(n))).count();
    let (a, b, p) = (count(ParamName::Alpha), count(ParamName::Beta), count(ParamName::Phi));
    let expected: Vec<ParamName> = (1..=a as u8)
        .map(ParamName::Alpha)
        .chain((1..=b as u8).map(ParamName::Beta))
        .chain((1..=p as u8).map(ParamName::Phi))
        .chain(std::iter::once(ParamName::Omega))
        .collect();
    if let Some(&param) = expected.iter().find(|n| !names.contains(n)) {
        return Err(InputSetError::NotSet { param });
    }
    if let Some(&extra) = names.iter().find(|n| !expected.contains(n)) {
        // A name past a gap: the gap is the missing one.
        let param = match extra {
            ParamName::Alpha(_) => ParamName::Alpha(a as u8 + 1),
            ParamName::Beta(_) => ParamName::Beta(b as u8 + 1),
            _ => ParamName::Phi(p as u8 + 1),
        };
        return Err(InputSetError::NotSet { param });
    }
    let all: Vec<usize> = (1..=b).collect();
    ParamSpace::new(a, b, p, &all).map_err(|e| InputSetError::Space { param: expected[expected.len() - 2], why: e.0 })
}

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Tied { params: Vec<ParamName>, rows: Vec<Vec<f64>> },
    Union(Vec<Product>),
}

#[derive(Clone, Debug, PartialEq)]
struct Product {
    axes: Vec<(Node, usize)>, // node and its number of choices
    names: Vec<String>,       // the axes' names
    len: usize,
}

impl Product {
    fn build(desc: &InputSetDesc) -> Result<(Product, Vec<ParamName>), InputSetError> {
        let mut axes = Vec::new();
        let mut names = Vec::new();
        let mut set: Vec<ParamName> = Vec::new();
        let mut len = 1usize;
        for axis in &desc.axes {
            let (node, count, params) = match &axis.choices {
                Choices::Tied { params, values } => {
                    let mut rows = Vec::with_capacity(values.len());
                    for (row, v) in values.iter().enumerate() {
                        if v.len() != 1 && v.len() != params.len() {
                            return Err(InputSetError::RowLength {
                                axis: axis.name.clone(),
                                row,
                                expected: params.len(),
                                got: v.len(),
                            });
                        }
                        if v.iter().any(|x| !x.is_finite()) {
                            return Err(InputSetError::NotFinite { axis: axis.name.clone(), row });
                        }
                        rows.push(if v.len() == 1 { vec![v[0]; params.len()] } else { v.clone() });
                    }
                    let n = rows.len();
                    (Node::Tied { params: params.clone(), rows }, n, params.clone())
                }
                Choices::Union(alts) => {
                    let mut products = Vec::new();
                    let mut first: Option<Vec<ParamName>> = None;
                    for (k, alt) in alts.iter().enumerate() {
                        let (p, mut params) = Product::build(alt)?;
                        params.sort();
                        match &first {
                            None => first = Some(params),
                            Some(f) if *f != params => {
                                return Err(InputSetError::AlternativesDiffer {
                                    axis: axis.name.clone(),
                                    alternative: k,
                                });
                            }
                            _ => {}
                        }
                        products.push(p);
                    }
                    let n = products.iter().fold(0usize, |n, p| n.saturating_add(p.len));
                    (Node::Union(products), n, first.unwrap_or_default())
                }
            };
            if count == 0 {
                return Err(InputSetError::EmptyAxis { axis: axis.name.clone() });
            }
            for p in params {
                if set.contains(&p) {
                    return Err(InputSetError::SetTwice { param: p, axis: axis.name.clone() });
                }
                set.push(p);
            }
            len = len.saturating_mul(count);
            axes.push((node, count));
            names.push(axis.name.clone());
        }
        Ok((Product { axes, names, len }, set))
    }

    fn names_of(&self, mut index: usize, out: &mut Vec<String>) {
        let mut picks = vec![0; self.axes.len()];
        for (a, (_, count)) in self.axes.iter().enumerate().rev() {
            picks[a] = index % count;
            index /= count;
        }
        for (a, (node, _)) in self.axes.iter().enumerate() {
            out.push(self.names[a].clone());
            if let Node::Union(alts) = node {
                let mut k = picks[a];
                for alt in alts {
                    if k < alt.len {
                        alt.names_of(k, out);
                        break;
                    }
                    k -= alt.len;
                }
            }
        }
    }

    fn assign(&self, mut index: usize, space: &ParamSpace, out: &mut [f64]) {
        for (node, count) in self.axes.iter().rev() {
            let k = index % count;
            index /= count;
            match node {
                Node::Tied { params, rows } => {
                    for (p, v) in params.iter().zip(&rows[k]) {
                        out[space.index(*p).expect("checked to be the set's")] = *v;
                    }
                }
                Node::Union(alts) => {
                    let mut k = k;
                    for alt in alts {
                        if k < alt.len {
                            alt.assign(k, space, out);
                            break;
                        }
                        k -= alt.len;
                    }
                }
            }
        }
    }
}

/// The most inputs a set may hold: a planner enumerates them (a million parameter sets are
/// about 150 MB).
pub const MAX_INPUTS: usize = 1_000_000;

/// A validated input set.
#[derive(Clone, Debug, PartialEq)]
pub struct InputSet {
    desc: InputSetDesc,
    root: Product,
    space: ParamSpace,
}

/// Table I of the paper: the crate's `data/table1.ron`, which the repository also links as
/// `scenarios/inputs/table1.ron`.
pub const TABLE1_RON: &str = include_str!("../data/table1.ron");

/// The evolved input set of the nine-module robot: the crate's `data/evolved.ron` (also
/// `scenarios/inputs/evolved.ron`), one input per Table I stance and behaviour (forward,
/// backward, turns, sideways, and a low crawl in the flat stance), found by CMA-ES over the
/// oscillator parameters (`python -m mtran.evolve`; BENCHMARKS.md compares it with Table I).
pub const EVOLVED_RON: &str = include_str!("../data/evolved.ron");

/// The learned input sets of the other built-in robots, as `learn NAME` wrote them: (set,
/// robot, RON). Each robot's default set.
const LEARNED: [(&str, &str, &str); 6] = [
    ("caterpillar9_learned", "caterpillar9", include_str!("../data/caterpillar9_learned.ron")),
    ("caterpillar5_learned", "caterpillar5", include_str!("../data/caterpillar5_learned.ron")),
    ("caterpillar3_learned", "caterpillar3", include_str!("../data/caterpillar3_learned.ron")),
    ("mini_walker_learned", "mini_walker", include_str!("../data/mini_walker_learned.ron")),
    ("folded5_learned", "folded5", include_str!("../data/folded5_learned.ron")),
    ("folded3_learned", "folded3", include_str!("../data/folded3_learned.ron")),
];

/// The names of the built-in input sets, for [`InputSet::builtin`]: the nine-module robot's
/// three, then each other built-in robot's learned set (`NAME_learned`).
pub const BUILTIN_INPUT_SETS: [&str; 9] = [
    "table1",
    "evolved",
    "table1_evolved",
    LEARNED[0].0,
    LEARNED[1].0,
    LEARNED[2].0,
    LEARNED[3].0,
    LEARNED[4].0,
    LEARNED[5].0,
];

impl InputSet {
    /// Validates a description: no empty axis, rows of the right length and finite, every
    /// member sets each parameter exactly once, the parameters make a space (`alpha1..n`,
    /// `beta1..m`, `phi1..k` with no gap, and `omega`), and at most [`MAX_INPUTS`] inputs.
    /// The stance of its members is every offset group until [`InputSet::for_space`] gives
    /// them a robot's.
    pub fn new(desc: InputSetDesc) -> Result<Self, InputSetError> {
        let (root, set) = Product::build(&desc)?;
        let space = space_of(&set)?;
        if root.len > MAX_INPUTS {
            return Err(InputSetError::TooLarge { len: root.len, max: MAX_INPUTS });
        }
        Ok(Self { desc, root, space })
    }

    /// The set for a robot of parameter space `space` (named `robot` in messages): an error
    /// naming the parameters the robot has and the set does not set, and those the set sets
    /// that the robot does not have; else the set whose members are parameters of `space`
    /// (its stance groups).
    pub fn for_space(mut self, space: &ParamSpace, robot: &str) -> Result<Self, InputSetError> {
        let mine: Vec<ParamName> = self.space.names().collect();
        let theirs: Vec<ParamName> = space.names().collect();
        let missing: Vec<ParamName> = theirs.iter().filter(|n| !mine.contains(n)).copied().collect();
        let extra: Vec<ParamName> = mine.iter().filter(|n| !theirs.contains(n)).copied().collect();
        if !missing.is_empty() || !extra.is_empty() {
            return Err(InputSetError::WrongRobot { robot: robot.into(), missing, extra });
        }
        self.space = *space;
        Ok(self)
    }

    /// The parameter space of the set's members.
    pub fn space(&self) -> ParamSpace {
        self.space
    }

    /// The paper's Table I: 2160 inputs of the nine-module robot.
    pub fn table1() -> Self {
        InputSet::from_ron(TABLE1_RON, "table1.ron")
            .and_then(|s| s.for_space(&ParamSpace::NINE_MODULE, "nine_module"))
            .expect("the shipped Table I is valid")
    }

    /// The evolved input set of the nine-module robot ([`EVOLVED_RON`]).
    pub fn evolved() -> Self {
        InputSet::from_ron(EVOLVED_RON, "evolved.ron")
            .and_then(|s| s.for_space(&ParamSpace::NINE_MODULE, "nine_module"))
            .expect("the shipped evolved set is valid")
    }

    /// Table I followed by the evolved set ([`InputSet::union`]): input `i < 2160` is Table
    /// I's input `i`, input `2160 + j` the evolved set's input `j`. The paper's behaviours
    /// for small, precise moves, the evolved ones for fast walking and turning.
    pub fn table1_evolved() -> Self {
        Self::union("table1_evolved", &[Self::table1(), Self::evolved()])
    }

    /// The members of `sets`, one set after the other, as one set named `name`: each set's
    /// inputs keep their order, and a set's input `i` is the union's input `i` plus the
    /// lengths of the sets before it.
    ///
    /// # Panics
    /// If the sets are not all of one parameter space (or `sets` is empty).
    pub fn union(name: &str, sets: &[InputSet]) -> Self {
        let axis = Axis { name: name.into(), choices: Choices::Union(sets.iter().map(|s| s.desc.clone()).collect()) };
        let mut set = InputSet::new(InputSetDesc { axes: vec![axis] }).expect("a union of valid sets is valid");
        assert!(sets.iter().all(|s| s.space == sets[0].space), "a union of sets of one parameter space");
        set.space = sets[0].space;
        set
    }

    /// A built-in input set by name (one of [`BUILTIN_INPUT_SETS`]), or `None`.
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "table1" => Some(Self::table1()),
            "evolved" => Some(Self::evolved()),
            "table1_evolved" => Some(Self::table1_evolved()),
            _ => {
                let (set, robot, text) = LEARNED.iter().find(|(n, _, _)| *n == name)?;
                let space = crate::robot::Robot::builtin(robot).expect("a built-in robot").space();
                let file = format!("{set}.ron");
                Some(InputSet::from_ron(text, &file).and_then(|s| s.for_space(&space, robot)).expect("a valid set"))
            }
        }
    }

    /// The built-in input set a scenario of robot `robot` gets when it names none: Table I
    /// for the nine-module robot (the paper's), a built-in robot's learned set
    /// (`NAME_learned`) for another; `None` for a robot with neither.
    pub fn default_name_for(robot: &str) -> Option<&'static str> {
        if robot == "nine_module" {
            return Some("table1");
        }
        LEARNED.iter().find(|(_, r, _)| *r == robot).map(|(n, _, _)| *n)
    }

    /// Parses and validates RON text; `file` labels errors.
    pub fn from_ron(text: &str, file: &str) -> Result<Self, InputSetError> {
        InputSet::new(from_ron_str(text, file)?)
    }

    /// Reads and validates a RON file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, InputSetError> {
        InputSet::new(from_ron_file(path.as_ref())?)
    }

    /// Reads a RON file for a robot of parameter space `space` (named `robot` in messages):
    /// [`InputSet::load`] then [`InputSet::for_space`], a parameter the robot does not have
    /// reported at the first place the file names it (`file:line:column`), one it does not
    /// set at the file's start.
    pub fn load_for(path: impl AsRef<Path>, space: &ParamSpace, robot: &str) -> Result<Self, InputSetError> {
        let path = path.as_ref();
        InputSet::load(path)?.for_space(space, robot).map_err(|e| {
            let InputSetError::WrongRobot { extra, .. } = &e else { return e };
            let text = std::fs::read_to_string(path).unwrap_or_default();
            let at = extra.first().and_then(|p| text.find(&format!("\"{p}\""))).unwrap_or(0);
            let line = text[..at].matches('\n').count() + 1;
            let column = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
            InputSetError::Source(SourceError {
                file: path.display().to_string(),
                line,
                column,
                message: e.to_string(),
            })
        })
    }

    /// The description.
    pub fn description(&self) -> &InputSetDesc {
        &self.desc
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.root.len
    }

    /// Whether the set has no members (never true for a validated set).
    pub fn is_empty(&self) -> bool {
        self.root.len == 0
    }

    /// Member `index` (the last axis varies fastest), or `None` past the end.
    pub fn get(&self, index: usize) -> Option<CoherentParams> {
        if index >= self.root.len {
            return None;
        }
        let mut v = vec![0.0; self.space.len()];
        self.root.assign(index, &self.space, &mut v);
        Some(self.space.from_values(&v).expect("rows were checked finite"))
    }

    /// The names of the axes that make member `index`, in the description's order, with the
    /// axes of the alternative it comes from after its union's name; `None` past the end.
    /// For the evolved set the last name says what the input is for (`"flat forward"`).
    pub fn names_of(&self, index: usize) -> Option<Vec<String>> {
        if index >= self.root.len {
            return None;
        }
        let mut out = Vec::new();
        self.root.names_of(index, &mut out);
        Some(out)
    }

    /// The member whose axis names end with `name` (the first one), if any: for example the
    /// evolved set's `"legged turn_left"`.
    pub fn find(&self, name: &str) -> Option<usize> {
        (0..self.len()).find(|&i| self.names_of(i).is_some_and(|n| n.last().is_some_and(|l| l == name)))
    }

    /// All members in index order.
    pub fn iter(&self) -> impl Iterator<Item = CoherentParams> + '_ {
        (0..self.len()).map(|i| self.get(i).expect("in range"))
    }

    /// `k` distinct member indices drawn uniformly without replacement (all of them, in
    /// index order, when `k >= len()`); the same `seed` gives the same draw.
    pub fn sample(&self, k: usize, seed: u64) -> Vec<usize> {
        if k >= self.len() {
            return (0..self.len()).collect();
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        rand::seq::index::sample(&mut rng, self.len(), k).into_vec()
    }
}

impl Serialize for InputSet {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.desc.serialize(s)
    }
}

impl<'de> Deserialize<'de> for InputSet {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        InputSet::new(InputSetDesc::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn table1_evolved_is_table1_then_the_evolved_set() {
        let (t, e, u) = (InputSet::table1(), InputSet::evolved(), InputSet::table1_evolved());
        assert_eq!(u.len(), t.len() + e.len());
        assert!(u.iter().take(t.len()).eq(t.iter()));
        assert!(u.iter().skip(t.len()).eq(e.iter()));
        assert_eq!(u.find("legged forward"), Some(t.len() + e.find("legged forward").unwrap()));
        assert_eq!(InputSet::builtin("table1_evolved"), Some(u));
    }

    #[test]
    fn table1_has_2160_distinct_members_matching_the_paper() {
        let set = InputSet::table1();
        assert_eq!(set.len(), 2160);
        let all: Vec<CoherentParams> = set.iter().collect();
        let distinct: HashSet<String> = all.iter().map(|p| p.to_string()).collect();
        assert_eq!(distinct.len(), 2160);
        // The four gaits of Figs. 5-8 and their reversals are members.
        for fig in ["fig5", "fig6", "fig7", "fig8"] {
            let p = CoherentParams::preset(fig).unwrap();
            assert!(all.contains(&p), "{fig}");
            assert!(all.contains(&p.reversed()), "{fig} reversed");
        }
        // Uniform phases tie phi1-3 and phi5.
        for p in &all {
            let phi = p.phi();
            let legged = phi[0] == -phi[1];
            if !legged {
                assert!(phi[0] == phi[1] && phi[1] == phi[2] && phi[2] == phi[4]);
                assert!([0.0, 20.0, -20.0].contains(&phi[3]));
            }
        }
        assert_eq!(set.get(2160), None);
    }

    #[test]
    fn the_evolved_set_keeps_table1s_three_stances() {
        let set = InputSet::evolved();
        assert!(set.len() >= 4, "{} inputs", set.len());
        let stances: HashSet<String> = InputSet::table1().iter().map(|p| format!("{:?}", &p.beta()[..4])).collect();
        for p in set.iter() {
            assert!(stances.contains(&format!("{:?}", &p.beta()[..4])), "{p}: beta1-4 outside Table I's stances");
        }
        assert_eq!(InputSet::builtin("evolved"), Some(set.clone()));
        assert_eq!(InputSet::builtin("table1"), Some(InputSet::table1()));
        assert_eq!(InputSet::builtin("tabel1"), None);
        // Each input is named after its stance and behaviour.
        let names: Vec<String> = (0..set.len()).map(|i| set.names_of(i).unwrap()[1].clone()).collect();
        assert!(names.iter().any(|n| n == "flat forward"), "{names:?}");
        for (i, n) in names.iter().enumerate() {
            assert_eq!(set.find(n), Some(i));
        }
        assert_eq!(set.names_of(set.len()), None);
        let t = InputSet::table1();
        assert_eq!(t.names_of(0).unwrap()[..3], ["alpha1-4", "alpha5,6", "beta1-4"]);
        assert_eq!(t.names_of(2159).unwrap().last().unwrap(), "omega");
    }

    #[test]
    fn samples_are_distinct_seeded_and_in_range() {
        let set = InputSet::table1();
        let a = set.sample(100, 7);
        let b = set.sample(100, 7);
        let c = set.sample(100, 8);
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_eq!(a.iter().collect::<HashSet<_>>().len(), 100);
        assert!(a.iter().all(|&i| i < 2160));
        assert_eq!(set.sample(5000, 1).len(), 2160);
    }

    #[test]
    fn bad_sets_fail_with_their_own_error() {
        let bad = |text: &str| InputSet::from_ron(text, "s.ron").unwrap_err();
        let head = r#"InputSet(axes: [(name: "rest", choices: Tied(params: ["alpha1","alpha2","alpha3","alpha4","alpha5","alpha6","beta1","beta2","beta3","beta4","beta5","beta6","phi1","phi2","phi3","phi4","phi5"], values: [[0]]))"#;
        assert!(matches!(bad(&format!("{head}])")), InputSetError::NotSet { param: ParamName::Omega }));
        assert!(matches!(
            bad(&format!(r#"{head}, (name: "w", choices: Tied(params: ["omega"], values: []))])"#)),
            InputSetError::EmptyAxis { .. }
        ));
        assert!(matches!(
            bad(&format!(r#"{head}, (name: "w", choices: Tied(params: ["omega", "phi1"], values: [[1, 2, 3]]))])"#)),
            InputSetError::RowLength { .. }
        ));
        assert!(matches!(
            bad(&format!(r#"{head}, (name: "w", choices: Tied(params: ["omega", "phi1"], values: [[1]]))])"#)),
            InputSetError::SetTwice { param: ParamName::Phi(1), .. }
        ));
        let ok = InputSet::from_ron(
            &format!(r#"{head}, (name: "w", choices: Tied(params: ["omega"], values: [[1], [2]]))])"#),
            "s.ron",
        )
        .unwrap();
        assert_eq!(ok.len(), 2);
        match bad(&format!(r#"{head}, (name: "w", choices: Tied(params: ["omegaa"], values: [[1]]))])"#)) {
            InputSetError::Source(e) => assert!(e.line == 1 && e.message.contains("omegaa")),
            e => panic!("{e}"),
        }
    }
}
