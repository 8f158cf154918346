//! The coherent parameters of paper Fig. 4: shared amplitudes and offsets (one per actuator
//! group), shared phase differences (one per kind of oscillator edge) and one angular velocity,
//! in degrees (and degrees per second). How many of each a robot has is its [`ParamSpace`]:
//! the nine-module robot's six amplitudes and offsets and five phase differences, a
//! caterpillar's fewer.

use crate::stance::Stance;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The most shared amplitude groups (and, separately, offset groups) a robot may have.
pub const MAX_GROUPS: usize = 12;

/// The most shared phase differences a robot may have.
pub const MAX_PHASES: usize = 16;

/// The name of one shared parameter: `alphaN` and `betaN` (`N` in `1..=`[`MAX_GROUPS`]),
/// `phiN` (`N` in `1..=`[`MAX_PHASES`]) or `omega`. Which of them a robot has is its
/// [`ParamSpace`]: the nine-module robot's are `alpha1..6`, `beta1..6`, `phi1..5` and `omega`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ParamName {
    /// Amplitude `alpha_n` of amplitude group `n` (from 1).
    Alpha(u8),
    /// Offset `beta_n` of offset group `n` (from 1).
    Beta(u8),
    /// Phase difference `phi_n` (from 1).
    Phi(u8),
    /// Angular velocity `omega`.
    Omega,
}

impl fmt::Display for ParamName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamName::Alpha(n) => write!(f, "alpha{n}"),
            ParamName::Beta(n) => write!(f, "beta{n}"),
            ParamName::Phi(n) => write!(f, "phi{n}"),
            ParamName::Omega => write!(f, "omega"),
        }
    }
}

/// A string that is not a parameter name.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown parameter `{0}` (expected alphaN or betaN with N in 1..=12, phiN with N in 1..=16, or omega)")]
pub struct UnknownParam(pub String);

impl FromStr for ParamName {
    type Err = UnknownParam;
    fn from_str(s: &str) -> Result<Self, UnknownParam> {
        let err = || UnknownParam(s.to_string());
        if s == "omega" {
            return Ok(ParamName::Omega);
        }
        let (kind, max): (fn(u8) -> ParamName, usize) = if s.starts_with("alpha") {
            (ParamName::Alpha, MAX_GROUPS)
        } else if s.starts_with("beta") {
            (ParamName::Beta, MAX_GROUPS)
        } else if s.starts_with("phi") {
            (ParamName::Phi, MAX_PHASES)
        } else {
            return Err(err());
        };
        let digits = s.trim_start_matches(|c: char| c.is_ascii_alphabetic());
        let n: u8 = digits.parse().map_err(|_| err())?;
        if (1..=max).contains(&(n as usize)) && !digits.starts_with('0') { Ok(kind(n)) } else { Err(err()) }
    }
}

impl Serialize for ParamName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for ParamName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Parameters that cannot be used: a value that is NaN or infinite, or a number of values
/// that is not the parameter space's.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A value that is NaN or infinite.
    #[error("parameter {name} is {value}: every parameter must be a finite number")]
    NotFinite {
        /// Which parameter.
        name: ParamName,
        /// Its value.
        value: f64,
    },
    /// A parameter the space does not have.
    #[error("parameter {name} is not one of this robot's ({space})")]
    NotInSpace {
        /// Which parameter.
        name: ParamName,
        /// The space's parameters, for the message.
        space: String,
    },
    /// The wrong number of values of one kind.
    #[error("{kind} needs {expected} values, got {got}")]
    Length {
        /// `"alpha"`, `"beta"` or `"phi"`.
        kind: &'static str,
        /// How many the space has.
        expected: usize,
        /// How many were given.
        got: usize,
    },
}

/// A robot's coherent parameters: how many shared amplitude groups (`alpha1..`), offset groups
/// (`beta1..`) and phase differences (`phi1..`) it has, `omega`, and which offset groups make
/// its stance ([`Stance`]). Each actuator takes one amplitude and one offset group (mirrored
/// actuators share them, as in the paper's Fig. 4), each oscillator edge one phase difference;
/// [`crate::robot::Robot::space`] gives a robot's.
///
/// # Example
/// ```
/// use mtran_core::params::{ParamName, ParamSpace};
/// let nine = ParamSpace::NINE_MODULE;
/// assert_eq!(nine.len(), 18);
/// assert_eq!(nine.names().last(), Some(ParamName::Omega));
/// let snake = ParamSpace::new(2, 2, 2, &[1, 2]).unwrap();
/// let p = snake.params(&[20.0, 20.0], &[0.0, 0.0], &[60.0, 60.0], 360.0).unwrap();
/// assert_eq!(p.stance().offsets(), &[0.0, 0.0]);
/// assert!(snake.params(&[20.0], &[0.0, 0.0], &[60.0, 60.0], 360.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ParamSpace {
    alpha: u8,
    beta: u8,
    phi: u8,
    /// Bit `k` set: offset group `k + 1` is part of the stance.
    stance: u16,
}

/// A parameter space that cannot be: more groups or phases than allowed, or a stance group
/// the space does not have.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct SpaceError(pub String);

impl ParamSpace {
    /// The nine-module robot's: `alpha1..6`, `beta1..6`, `phi1..5`, `omega`, its stance the
    /// leg offsets `beta1..4` (Module 1's `beta5, beta6` turn it in the ground plane and do
    /// not change what it stands on).
    pub const NINE_MODULE: ParamSpace = ParamSpace { alpha: 6, beta: 6, phi: 5, stance: 0b1111 };

    /// A space of `alpha` amplitude groups, `beta` offset groups and `phi` phase differences,
    /// whose stance is the offset groups `stance` (numbered from 1).
    pub fn new(alpha: usize, beta: usize, phi: usize, stance: &[usize]) -> Result<Self, SpaceError> {
        for (kind, n, max) in [
            ("amplitude groups", alpha, MAX_GROUPS),
            ("offset groups", beta, MAX_GROUPS),
            ("phase differences", phi, MAX_PHASES),
        ] {
            if n > max {
                return Err(SpaceError(format!("{n} {kind}: at most {max} are allowed")));
            }
        }
        let mut mask = 0u16;
        for &k in stance {
            if k == 0 || k > beta {
                return Err(SpaceError(format!("stance group beta{k} is not one of the {beta} offset groups")));
            }
            mask |= 1 << (k - 1);
        }
        Ok(Self { alpha: alpha as u8, beta: beta as u8, phi: phi as u8, stance: mask })
    }

    /// The space of parameters given as values of these lengths, the stance every offset group
    /// (what parameters read without a robot get; [`ParamSpace::adopt`] gives them a robot's).
    fn of_lengths(alpha: usize, beta: usize, phi: usize) -> Result<Self, ParamError> {
        let all: Vec<usize> = (1..=beta.min(MAX_GROUPS)).collect();
        Self::new(alpha, beta, phi, &all).map_err(|_| {
            let (kind, expected, got) = if alpha > MAX_GROUPS {
                ("alpha", MAX_GROUPS, alpha)
            } else if beta > MAX_GROUPS {
                ("beta", MAX_GROUPS, beta)
            } else {
                ("phi", MAX_PHASES, phi)
            };
            ParamError::Length { kind, expected, got }
        })
    }

    /// Number of amplitude groups.
    pub fn alpha_count(&self) -> usize {
        self.alpha as usize
    }

    /// Number of offset groups.
    pub fn beta_count(&self) -> usize {
        self.beta as usize
    }

    /// Number of phase differences.
    pub fn phi_count(&self) -> usize {
        self.phi as usize
    }

    /// Number of parameters, `omega` included.
    pub fn len(&self) -> usize {
        self.alpha_count() + self.beta_count() + self.phi_count() + 1
    }

    /// Never true: every space has `omega`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The parameters, in the order `alpha1.., beta1.., phi1.., omega`.
    pub fn names(&self) -> impl Iterator<Item = ParamName> + use<> {
        (1..=self.alpha)
            .map(ParamName::Alpha)
            .chain((1..=self.beta).map(ParamName::Beta))
            .chain((1..=self.phi).map(ParamName::Phi))
            .chain(std::iter::once(ParamName::Omega))
    }

    /// Position of `name` in [`ParamSpace::names`], or `None` if the space does not have it.
    pub fn index(&self, name: ParamName) -> Option<usize> {
        let (a, b, p) = (self.alpha_count(), self.beta_count(), self.phi_count());
        match name {
            ParamName::Alpha(n) if (1..=a).contains(&(n as usize)) => Some(n as usize - 1),
            ParamName::Beta(n) if (1..=b).contains(&(n as usize)) => Some(a + n as usize - 1),
            ParamName::Phi(n) if (1..=p).contains(&(n as usize)) => Some(a + b + n as usize - 1),
            ParamName::Omega => Some(a + b + p),
            _ => None,
        }
    }

    /// Whether the space has `name`.
    pub fn contains(&self, name: ParamName) -> bool {
        self.index(name).is_some()
    }

    /// The offset groups that make the stance, in order.
    pub fn stance_groups(&self) -> impl Iterator<Item = ParamName> + use<> {
        let mask = self.stance;
        (1..=self.beta).filter(move |k| mask & (1 << (k - 1)) != 0).map(ParamName::Beta)
    }

    /// Parameters of this space from amplitudes, offsets, phase differences (degrees) and
    /// `omega` (degrees per second): the lengths must be the space's, every value finite.
    pub fn params(&self, alpha: &[f64], beta: &[f64], phi: &[f64], omega: f64) -> Result<CoherentParams, ParamError> {
        for (kind, v, n) in
            [("alpha", alpha, self.alpha_count()), ("beta", beta, self.beta_count()), ("phi", phi, self.phi_count())]
        {
            if v.len() != n {
                return Err(ParamError::Length { kind, expected: n, got: v.len() });
            }
        }
        let mut p = CoherentParams {
            alpha: [0.0; MAX_GROUPS],
            beta: [0.0; MAX_GROUPS],
            phi: [0.0; MAX_PHASES],
            omega,
            space: *self,
        };
        p.alpha[..alpha.len()].copy_from_slice(alpha);
        p.beta[..beta.len()].copy_from_slice(beta);
        p.phi[..phi.len()].copy_from_slice(phi);
        p.check()?;
        Ok(p)
    }

    /// Parameters of this space from one value per parameter in [`ParamSpace::names`]' order.
    pub fn from_values(&self, values: &[f64]) -> Result<CoherentParams, ParamError> {
        let (a, b, p) = (self.alpha_count(), self.beta_count(), self.phi_count());
        if values.len() != self.len() {
            return Err(ParamError::Length { kind: "parameters", expected: self.len(), got: values.len() });
        }
        self.params(&values[..a], &values[a..a + b], &values[a + b..a + b + p], values[a + b + p])
    }

    /// `params` as parameters of this space (its stance groups), if they have its numbers of
    /// amplitudes, offsets and phases.
    pub fn adopt(&self, params: &CoherentParams) -> Result<CoherentParams, ParamError> {
        self.params(params.alpha(), params.beta(), params.phi(), params.omega)
    }
}

impl fmt::Display for ParamSpace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let range = |f: &mut fmt::Formatter<'_>, kind: &str, n: u8| match n {
            0 => Ok(()),
            1 => write!(f, "{kind}1, "),
            n => write!(f, "{kind}1..{n}, "),
        };
        range(f, "alpha", self.alpha)?;
        range(f, "beta", self.beta)?;
        range(f, "phi", self.phi)?;
        write!(f, "omega")
    }
}

/// One complete input of the planner: a robot's shared parameters (paper Fig. 4), of its
/// [`ParamSpace`].
///
/// All values are in degrees (`omega` in degrees per second); they are checked finite when
/// built. The robot description maps them onto actuators and edges
/// ([`crate::robot::Robot::drive`]). Two parameter sets are equal when they have the same
/// values (the stance groups of their spaces do not enter).
///
/// # Example
/// ```
/// use mtran_core::params::CoherentParams;
/// let p = CoherentParams::preset("fig6").unwrap();
/// assert_eq!(p.alpha()[0], 5.0);
/// assert_eq!(p.reversed().phi()[0], -90.0);
/// assert!(CoherentParams::new([0.0; 6], [0.0; 6], [f64::NAN; 5], 180.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(try_from = "RawParams", into = "RawParams")]
pub struct CoherentParams {
    alpha: [f64; MAX_GROUPS],
    beta: [f64; MAX_GROUPS],
    phi: [f64; MAX_PHASES],
    omega: f64,
    space: ParamSpace,
}

impl PartialEq for CoherentParams {
    fn eq(&self, o: &Self) -> bool {
        self.alpha() == o.alpha() && self.beta() == o.beta() && self.phi() == o.phi() && self.omega == o.omega
    }
}

/// The serialised form of [`CoherentParams`] (checked on the way in).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParams {
    alpha: Vec<f64>,
    beta: Vec<f64>,
    phi: Vec<f64>,
    omega: f64,
}

impl TryFrom<RawParams> for CoherentParams {
    type Error = String;
    fn try_from(r: RawParams) -> Result<Self, String> {
        let space = ParamSpace::of_lengths(r.alpha.len(), r.beta.len(), r.phi.len()).map_err(|e| e.to_string())?;
        space.params(&r.alpha, &r.beta, &r.phi, r.omega).map_err(|e| e.to_string())
    }
}

impl From<CoherentParams> for RawParams {
    fn from(p: CoherentParams) -> Self {
        RawParams { alpha: p.alpha().to_vec(), beta: p.beta().to_vec(), phi: p.phi().to_vec(), omega: p.omega }
    }
}

/// Names of the presets of [`CoherentParams::preset`].
pub const PRESETS: [&str; 4] = ["fig5", "fig6", "fig7", "fig8"];

impl CoherentParams {
    /// Parameters of the nine-module robot ([`ParamSpace::NINE_MODULE`]) from amplitudes,
    /// offsets, phase differences (degrees) and `omega` (degrees per second); any NaN or
    /// infinite value is an error naming it. Another robot's are made by its space,
    /// [`ParamSpace::params`].
    pub fn new(alpha: [f64; 6], beta: [f64; 6], phi: [f64; 5], omega: f64) -> Result<Self, ParamError> {
        ParamSpace::NINE_MODULE.params(&alpha, &beta, &phi, omega)
    }

    fn check(&self) -> Result<(), ParamError> {
        for name in self.space.names() {
            let value = self.get(name).expect("a name of its own space");
            if !value.is_finite() {
                return Err(ParamError::NotFinite { name, value });
            }
        }
        Ok(())
    }

    /// The nine-module robot's parameters of the paper's Figs. 5-8 (`"fig5"` .. `"fig8"`,
    /// MODEL.md section 5), or `None` for another name.
    pub fn preset(name: &str) -> Option<Self> {
        let legged_beta = [0.0, 10.0, 20.0, 40.0];
        let legged_phi = [90.0, -90.0, 90.0, 90.0, -90.0];
        let (alpha, beta, phi) = match name {
            "fig5" => {
                ([10.0, 10.0, 10.0, 10.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, -90.0, 90.0], [30.0, 30.0, 30.0, 0.0, 30.0])
            }
            "fig6" => (
                [5.0, 5.0, 5.0, 5.0, 0.0, 0.0],
                [legged_beta[0], legged_beta[1], legged_beta[2], legged_beta[3], -90.0, 90.0],
                legged_phi,
            ),
            "fig7" => ([5.0; 6], [0.0, 0.0, 0.0, 0.0, -80.0, 80.0], [30.0, 30.0, 30.0, 20.0, 30.0]),
            "fig8" => {
                ([5.0; 6], [legged_beta[0], legged_beta[1], legged_beta[2], legged_beta[3], -80.0, 80.0], legged_phi)
            }
            _ => return None,
        };
        Some(Self::new(alpha, beta, phi, 180.0).expect("the presets are finite"))
    }

    /// The same motion run backwards: every phase difference negated.
    pub fn reversed(&self) -> Self {
        let mut p = *self;
        p.phi.iter_mut().for_each(|x| *x = -*x);
        p
    }

    /// The parameter space these parameters belong to.
    pub fn space(&self) -> ParamSpace {
        self.space
    }

    /// Amplitudes `alpha1..`, degrees.
    pub fn alpha(&self) -> &[f64] {
        &self.alpha[..self.space.alpha_count()]
    }
    /// Offsets `beta1..`, degrees.
    pub fn beta(&self) -> &[f64] {
        &self.beta[..self.space.beta_count()]
    }
    /// Phase differences `phi1..`, degrees.
    pub fn phi(&self) -> &[f64] {
        &self.phi[..self.space.phi_count()]
    }
    /// Angular velocity, degrees per second.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Every value in [`ParamSpace::names`]' order.
    pub fn values(&self) -> Vec<f64> {
        self.alpha().iter().chain(self.beta()).chain(self.phi()).copied().chain(std::iter::once(self.omega)).collect()
    }

    /// The stance: the offsets of the space's stance groups ([`Stance`]; for the nine-module
    /// robot the leg offsets `beta1..4`).
    pub fn stance(&self) -> Stance {
        Stance::of(self.space.stance_groups().map(|g| self.get(g).expect("a group of its own space")))
    }

    /// One parameter by name, degrees (or degrees per second), or `None` if the space does not
    /// have it.
    pub fn get(&self, name: ParamName) -> Option<f64> {
        self.space.index(name)?;
        Some(match name {
            ParamName::Alpha(n) => self.alpha[n as usize - 1],
            ParamName::Beta(n) => self.beta[n as usize - 1],
            ParamName::Phi(n) => self.phi[n as usize - 1],
            ParamName::Omega => self.omega,
        })
    }

    /// A copy with one parameter changed; NaN or infinite values and parameters the space does
    /// not have are rejected.
    pub fn with(&self, name: ParamName, value: f64) -> Result<Self, ParamError> {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name, value });
        }
        if !self.space.contains(name) {
            return Err(ParamError::NotInSpace { name, space: self.space.to_string() });
        }
        let mut p = *self;
        match name {
            ParamName::Alpha(n) => p.alpha[n as usize - 1] = value,
            ParamName::Beta(n) => p.beta[n as usize - 1] = value,
            ParamName::Phi(n) => p.phi[n as usize - 1] = value,
            ParamName::Omega => p.omega = value,
        }
        Ok(p)
    }
}

impl fmt::Display for CoherentParams {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "alpha={:?}, beta={:?}, phi={:?}, omega={}", self.alpha(), self.beta(), self.phi(), self.omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_names_fail() {
        let nine = ParamSpace::NINE_MODULE;
        for n in nine.names() {
            assert_eq!(n.to_string().parse::<ParamName>().unwrap(), n);
        }
        for (i, n) in nine.names().enumerate() {
            assert_eq!(nine.index(n), Some(i));
        }
        assert_eq!(nine.len(), 18);
        assert_eq!(nine.index(ParamName::Alpha(7)), None);
        assert_eq!(nine.to_string(), "alpha1..6, beta1..6, phi1..5, omega");
        assert_eq!("alpha12".parse::<ParamName>(), Ok(ParamName::Alpha(12)));
        for bad in ["alpha0", "alpha13", "phi17", "beta", "gamma1", "alpha01", "omega2"] {
            assert!(bad.parse::<ParamName>().is_err(), "{bad}");
        }
    }

    #[test]
    fn presets_match_the_paper() {
        let f6 = CoherentParams::preset("fig6").unwrap();
        assert_eq!(f6.beta(), [0.0, 10.0, 20.0, 40.0, -90.0, 90.0]);
        assert_eq!(f6.phi(), [90.0, -90.0, 90.0, 90.0, -90.0]);
        let f8 = CoherentParams::preset("fig8").unwrap();
        assert_eq!(f8.alpha()[4], 5.0);
        assert_eq!(f8.beta()[4..], [-80.0, 80.0]);
        assert!(CoherentParams::preset("fig9").is_none());
        assert_eq!(f6.reversed().reversed(), f6);
    }

    #[test]
    fn non_finite_values_are_rejected_by_name() {
        let e = CoherentParams::new([0.0; 6], [0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0], [0.0; 5], 1.0).unwrap_err();
        assert!(matches!(e, ParamError::NotFinite { name: ParamName::Beta(2), .. }), "{e}");
        let p = CoherentParams::preset("fig5").unwrap();
        assert!(p.with(ParamName::Omega, f64::NAN).is_err());
        let back: Result<CoherentParams, _> =
            ron::from_str("(alpha: [1,1,1,1,1,1], beta: [0,0,0,0,0,0], phi: [0,0,0,0,0], omega: inf)");
        assert!(back.unwrap_err().to_string().contains("omega"));
        let short: Result<CoherentParams, _> =
            ron::from_str("(alpha: [1,1,1,1,1,1], beta: [0,0,0,0,0,0], phi: [0,0,0,0], omega: 1)");
        // Read without a robot, the lengths make the space; a robot's space checks them.
        assert_eq!(short.unwrap().phi().len(), 4);
        let ok: CoherentParams =
            ron::from_str("(alpha: [1,1,1,1,1,1], beta: [0,0,0,0,0,0], phi: [0,0,0,0,0], omega: 1)").unwrap();
        assert_eq!(ok.omega(), 1.0);
        assert_eq!(ok, ParamSpace::NINE_MODULE.adopt(&ok).unwrap());
        let e = ParamSpace::NINE_MODULE.params(&[1.0; 6], &[0.0; 6], &[0.0; 4], 1.0).unwrap_err().to_string();
        assert!(e.contains("phi needs 5 values, got 4"), "{e}");
        assert!(p.with(ParamName::Alpha(7), 1.0).unwrap_err().to_string().contains("not one of this robot's"));
    }

    #[test]
    fn the_nine_module_stance_is_its_leg_offsets() {
        let p = CoherentParams::preset("fig6").unwrap();
        assert_eq!(p.stance().offsets(), &[0.0, 10.0, 20.0, 40.0]);
        let all = ParamSpace::new(6, 6, 5, &[1, 2, 3, 4, 5, 6]).unwrap().adopt(&p).unwrap();
        assert_eq!(all.stance().offsets().len(), 6);
        assert_eq!(all, p, "the stance groups are not part of the values");
        assert!(ParamSpace::new(2, 2, 1, &[3]).is_err());
        assert!(ParamSpace::new(13, 2, 1, &[]).is_err());
    }
}
