//! The coherent parameters of paper Fig. 4: six shared amplitudes and offsets, five shared
//! phase differences and one angular velocity, in degrees (and degrees per second).

use crate::stance::Stance;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The name of one shared parameter: `alpha1..6`, `beta1..6`, `phi1..5` or `omega`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ParamName {
    /// Amplitude `alpha_n`, `n` in 1..=6.
    Alpha(u8),
    /// Offset `beta_n`, `n` in 1..=6.
    Beta(u8),
    /// Phase difference `phi_n`, `n` in 1..=5.
    Phi(u8),
    /// Angular velocity `omega`.
    Omega,
}

impl ParamName {
    /// All 18 names, in the order `alpha1..6, beta1..6, phi1..5, omega`.
    pub fn all() -> impl Iterator<Item = ParamName> {
        (1..=6)
            .map(ParamName::Alpha)
            .chain((1..=6).map(ParamName::Beta))
            .chain((1..=5).map(ParamName::Phi))
            .chain(std::iter::once(ParamName::Omega))
    }

    /// Position in [`ParamName::all`].
    pub fn index(self) -> usize {
        match self {
            ParamName::Alpha(n) => n as usize - 1,
            ParamName::Beta(n) => 5 + n as usize,
            ParamName::Phi(n) => 11 + n as usize,
            ParamName::Omega => 17,
        }
    }

    /// Number of parameter names.
    pub const COUNT: usize = 18;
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

/// A string that is not one of the parameter names.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown parameter `{0}` (expected alpha1..alpha6, beta1..beta6, phi1..phi5 or omega)")]
pub struct UnknownParam(pub String);

impl FromStr for ParamName {
    type Err = UnknownParam;
    fn from_str(s: &str) -> Result<Self, UnknownParam> {
        let err = || UnknownParam(s.to_string());
        if s == "omega" {
            return Ok(ParamName::Omega);
        }
        let (kind, max): (fn(u8) -> ParamName, u8) = if s.starts_with("alpha") {
            (ParamName::Alpha, 6)
        } else if s.starts_with("beta") {
            (ParamName::Beta, 6)
        } else if s.starts_with("phi") {
            (ParamName::Phi, 5)
        } else {
            return Err(err());
        };
        let digits = s.trim_start_matches(|c: char| c.is_ascii_alphabetic());
        let n: u8 = digits.parse().map_err(|_| err())?;
        if (1..=max).contains(&n) && !digits.starts_with('0') { Ok(kind(n)) } else { Err(err()) }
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

/// A parameter value that is NaN or infinite.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("parameter {name} is {value}: every parameter must be a finite number")]
pub struct ParamError {
    /// Which parameter.
    pub name: ParamName,
    /// Its value.
    pub value: f64,
}

/// One complete input of the planner: the shared parameters of paper Fig. 4.
///
/// All values are in degrees (`omega` in degrees per second); they are checked finite when
/// built. The robot description maps them onto actuators and edges
/// ([`crate::robot::Robot::drive`]).
///
/// # Example
/// ```
/// use mtran_core::params::CoherentParams;
/// let p = CoherentParams::preset("fig6").unwrap();
/// assert_eq!(p.alpha()[0], 5.0);
/// assert_eq!(p.reversed().phi()[0], -90.0);
/// assert!(CoherentParams::new([0.0; 6], [0.0; 6], [f64::NAN; 5], 180.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawParams", into = "RawParams")]
pub struct CoherentParams {
    alpha: [f64; 6],
    beta: [f64; 6],
    phi: [f64; 5],
    omega: f64,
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
        fn fixed<const N: usize>(name: &str, v: Vec<f64>) -> Result<[f64; N], String> {
            let n = v.len();
            v.try_into().map_err(|_| format!("{name} needs {N} values, got {n}"))
        }
        CoherentParams::new(fixed("alpha", r.alpha)?, fixed("beta", r.beta)?, fixed("phi", r.phi)?, r.omega)
            .map_err(|e| e.to_string())
    }
}

impl From<CoherentParams> for RawParams {
    fn from(p: CoherentParams) -> Self {
        RawParams { alpha: p.alpha.to_vec(), beta: p.beta.to_vec(), phi: p.phi.to_vec(), omega: p.omega }
    }
}

/// Names of the presets of [`CoherentParams::preset`].
pub const PRESETS: [&str; 4] = ["fig5", "fig6", "fig7", "fig8"];

impl CoherentParams {
    /// Parameters from amplitudes, offsets, phase differences (degrees) and `omega`
    /// (degrees per second); any NaN or infinite value is an error naming it.
    pub fn new(alpha: [f64; 6], beta: [f64; 6], phi: [f64; 5], omega: f64) -> Result<Self, ParamError> {
        let p = Self { alpha, beta, phi, omega };
        for name in ParamName::all() {
            let value = p.get(name);
            if !value.is_finite() {
                return Err(ParamError { name, value });
            }
        }
        Ok(p)
    }

    /// The parameters of the paper's Figs. 5-8 (`"fig5"` .. `"fig8"`, MODEL.md section 5), or
    /// `None` for another name.
    pub fn preset(name: &str) -> Option<Self> {
        let legged_beta = [0.0, 10.0, 20.0, 40.0];
        let legged_phi = [90.0, -90.0, 90.0, 90.0, -90.0];
        let p = match name {
            "fig5" => Self {
                alpha: [10.0, 10.0, 10.0, 10.0, 0.0, 0.0],
                beta: [0.0, 0.0, 0.0, 0.0, -90.0, 90.0],
                phi: [30.0, 30.0, 30.0, 0.0, 30.0],
                omega: 180.0,
            },
            "fig6" => Self {
                alpha: [5.0, 5.0, 5.0, 5.0, 0.0, 0.0],
                beta: [legged_beta[0], legged_beta[1], legged_beta[2], legged_beta[3], -90.0, 90.0],
                phi: legged_phi,
                omega: 180.0,
            },
            "fig7" => Self {
                alpha: [5.0; 6],
                beta: [0.0, 0.0, 0.0, 0.0, -80.0, 80.0],
                phi: [30.0, 30.0, 30.0, 20.0, 30.0],
                omega: 180.0,
            },
            "fig8" => Self {
                alpha: [5.0; 6],
                beta: [legged_beta[0], legged_beta[1], legged_beta[2], legged_beta[3], -80.0, 80.0],
                phi: legged_phi,
                omega: 180.0,
            },
            _ => return None,
        };
        Some(p)
    }

    /// The same motion run backwards: every phase difference negated.
    pub fn reversed(&self) -> Self {
        let mut p = *self;
        p.phi.iter_mut().for_each(|x| *x = -*x);
        p
    }

    /// Amplitudes `alpha1..6`, degrees.
    pub fn alpha(&self) -> [f64; 6] {
        self.alpha
    }
    /// Offsets `beta1..6`, degrees.
    pub fn beta(&self) -> [f64; 6] {
        self.beta
    }
    /// Phase differences `phi1..5`, degrees.
    pub fn phi(&self) -> [f64; 5] {
        self.phi
    }
    /// Angular velocity, degrees per second.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The stance: the leg offsets `beta1..4` ([`Stance`]).
    pub fn stance(&self) -> Stance {
        Stance { beta: [self.beta[0], self.beta[1], self.beta[2], self.beta[3]] }
    }

    /// One parameter by name, degrees (or degrees per second).
    pub fn get(&self, name: ParamName) -> f64 {
        match name {
            ParamName::Alpha(n) => self.alpha[n as usize - 1],
            ParamName::Beta(n) => self.beta[n as usize - 1],
            ParamName::Phi(n) => self.phi[n as usize - 1],
            ParamName::Omega => self.omega,
        }
    }

    /// A copy with one parameter changed; NaN or infinite values are rejected.
    pub fn with(&self, name: ParamName, value: f64) -> Result<Self, ParamError> {
        if !value.is_finite() {
            return Err(ParamError { name, value });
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
        write!(f, "alpha={:?}, beta={:?}, phi={:?}, omega={}", self.alpha, self.beta, self.phi, self.omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_names_fail() {
        for n in ParamName::all() {
            assert_eq!(n.to_string().parse::<ParamName>().unwrap(), n);
        }
        for (i, n) in ParamName::all().enumerate() {
            assert_eq!(n.index(), i);
        }
        for bad in ["alpha0", "alpha7", "phi6", "beta", "gamma1", "alpha01", "omega2"] {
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
        assert_eq!(e.name, ParamName::Beta(2));
        let p = CoherentParams::preset("fig5").unwrap();
        assert!(p.with(ParamName::Omega, f64::NAN).is_err());
        let back: Result<CoherentParams, _> =
            ron::from_str("(alpha: [1,1,1,1,1,1], beta: [0,0,0,0,0,0], phi: [0,0,0,0,0], omega: inf)");
        assert!(back.unwrap_err().to_string().contains("omega"));
        let short: Result<CoherentParams, _> =
            ron::from_str("(alpha: [1,1,1,1,1,1], beta: [0,0,0,0,0,0], phi: [0,0,0,0], omega: 1)");
        assert!(short.unwrap_err().to_string().contains("phi needs 5 values, got 4"));
        let ok: CoherentParams =
            ron::from_str("(alpha: [1,1,1,1,1,1], beta: [0,0,0,0,0,0], phi: [0,0,0,0,0], omega: 1)").unwrap();
        assert_eq!(ok.omega(), 1.0);
    }
}
