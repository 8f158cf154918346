//! Integration of the phase-synchronisation equations (paper eqs. 2-3).
//!
//! `dtheta_i/dt = omega - k sum_j (theta_i - theta_j - phi_ij)` is linear with constant
//! coefficients, so it is integrated exactly: with `L` the network's Laplacian and `theta*`
//! the equilibrium pattern (`L theta* = B phi`),
//! `theta(t + dt) = theta* + exp(-k L dt) (theta(t) - theta*) + omega dt`.
//! `exp(-k L dt)` comes from one symmetric eigendecomposition of `L`, made when the integrator
//! is built, and is cached for the last time step used.

use crate::network::OscillatorNetwork;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The synchronisation gain `k` of the paper, in 1/s.
pub const DEFAULT_GAIN: f64 = 10.0;

/// What drives the oscillators: per-actuator amplitude and offset, per-edge phase difference
/// and the common angular velocity, all in radians (and radians per second).
///
/// Built from [`crate::params::CoherentParams`] through a robot description
/// ([`crate::robot::Robot::drive`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// Amplitude `alpha_i` per actuator, radians.
    pub alpha: Vec<f64>,
    /// Offset `beta_i` per actuator, radians.
    pub beta: Vec<f64>,
    /// Phase difference per edge, radians (`theta_from - theta_to` converges to it).
    pub phi: Vec<f64>,
    /// Angular velocity `omega`, radians per second.
    pub omega: f64,
}

/// The part of the integrator that depends only on the network and the gain; shared by every
/// [`Oscillators`] of one robot.
#[derive(Debug)]
struct Spectrum {
    eigvecs: DMatrix<f64>,
    eigvals: DVector<f64>,
}

/// The oscillator network in motion: phases, the drive in force and the exact integrator.
///
/// Phases continue unchanged when the drive changes ([`Oscillators::set_drive`]), as the paper
/// requires of a planner input that switches every `dt`.
#[derive(Clone, Debug)]
pub struct Oscillators {
    network: Arc<OscillatorNetwork>,
    gain: f64,
    spectrum: Arc<Spectrum>,
    drive: Drive,
    theta_star: Vec<f64>,
    theta: Vec<f64>,
    cached: Option<(f64, Arc<DMatrix<f64>>)>,
}

impl Oscillators {
    /// Oscillators on `network` with gain `k` (1/s), all phases zero, driven by `drive`.
    ///
    /// # Panics
    /// If `drive` does not have one amplitude and offset per node and one phase per edge, or
    /// `gain` is not finite and positive: both are programming errors, since a validated robot
    /// builds its drives.
    pub fn new(network: Arc<OscillatorNetwork>, gain: f64, drive: Drive) -> Self {
        assert!(gain.is_finite() && gain > 0.0, "gain must be positive");
        let n = network.node_count();
        let l = DMatrix::from_row_slice(n, n, &network.laplacian());
        let eig = SymmetricEigen::new(l);
        let spectrum = Arc::new(Spectrum { eigvecs: eig.eigenvectors, eigvals: eig.eigenvalues });
        let mut s = Self {
            network,
            gain,
            spectrum,
            theta_star: Vec::new(),
            drive: Drive { alpha: vec![], beta: vec![], phi: vec![], omega: 0.0 },
            theta: vec![0.0; n],
            cached: None,
        };
        s.set_drive(drive);
        s
    }

    /// The network.
    pub fn network(&self) -> &OscillatorNetwork {
        &self.network
    }

    /// The gain `k`, 1/s.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// Replaces the drive; the phases carry on from where they are.
    ///
    /// # Panics
    /// If the drive's sizes do not match the network.
    pub fn set_drive(&mut self, drive: Drive) {
        let n = self.network.node_count();
        assert_eq!(drive.alpha.len(), n, "one amplitude per oscillator");
        assert_eq!(drive.beta.len(), n, "one offset per oscillator");
        assert_eq!(drive.phi.len(), self.network.edge_count(), "one phase per edge");
        self.theta_star = self.network.equilibrium(&drive.phi);
        self.drive = drive;
    }

    /// The drive in force.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// Current phases, radians (not wrapped: they grow at `omega`).
    pub fn phases(&self) -> &[f64] {
        &self.theta
    }

    /// Sets the phases.
    ///
    /// # Panics
    /// If `theta.len()` differs from the number of oscillators.
    pub fn set_phases(&mut self, theta: &[f64]) {
        assert_eq!(theta.len(), self.theta.len(), "one phase per oscillator");
        self.theta.copy_from_slice(theta);
    }

    /// `exp(-k L dt)`, cached for the last `dt`.
    fn propagator(&mut self, dt: f64) -> Arc<DMatrix<f64>> {
        if let Some((cdt, p)) = &self.cached {
            if *cdt == dt {
                return p.clone();
            }
        }
        let s = &self.spectrum;
        let decay = s.eigvals.map(|l| (-self.gain * l * dt).exp());
        let p = &s.eigvecs * DMatrix::from_diagonal(&decay) * s.eigvecs.transpose();
        let p = Arc::new(p);
        self.cached = Some((dt, p.clone()));
        p
    }

    /// Advances the phases exactly by `dt` seconds (any `dt >= 0`).
    pub fn step(&mut self, dt: f64) {
        let p = self.propagator(dt);
        let n = self.theta.len();
        let dev: Vec<f64> = (0..n).map(|i| self.theta[i] - self.theta_star[i]).collect();
        let adv = self.drive.omega * dt;
        for i in 0..n {
            let mut acc = 0.0;
            for (j, d) in dev.iter().enumerate() {
                acc += p[(i, j)] * d;
            }
            self.theta[i] = self.theta_star[i] + acc + adv;
        }
    }

    /// `dtheta_i/dt` of eq. (2) at the current phases, rad/s.
    pub fn rates(&self) -> Vec<f64> {
        let mut r = vec![self.drive.omega; self.theta.len()];
        for (k, e) in self.network.edges().iter().enumerate() {
            let d = self.theta[e.from.0] - self.theta[e.to.0] - self.drive.phi[k];
            r[e.from.0] -= self.gain * d;
            r[e.to.0] += self.gain * d;
        }
        r
    }

    /// Actuator outputs `a_i = beta_i + alpha_i sin theta_i` clamped to `[lo, hi]` (radians),
    /// and their time derivatives (zero where the output is clamped), into `a` and `da`.
    pub fn outputs_into(&self, lo: f64, hi: f64, a: &mut [f64], da: &mut [f64]) {
        // The rates of eq. (2), accumulated in `da` (no allocation: this runs every physics step).
        da.fill(self.drive.omega);
        for (k, e) in self.network.edges().iter().enumerate() {
            let d = self.theta[e.from.0] - self.theta[e.to.0] - self.drive.phi[k];
            da[e.from.0] -= self.gain * d;
            da[e.to.0] += self.gain * d;
        }
        for i in 0..self.theta.len() {
            let rate = da[i];
            let (s, c) = self.theta[i].sin_cos();
            let raw = self.drive.beta[i] + self.drive.alpha[i] * s;
            if raw < lo || raw > hi {
                a[i] = raw.clamp(lo, hi);
                da[i] = 0.0;
            } else {
                a[i] = raw;
                da[i] = self.drive.alpha[i] * c * rate;
            }
        }
    }

    /// Outputs and derivatives as new vectors; see [`Oscillators::outputs_into`].
    pub fn outputs(&self, lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.theta.len();
        let (mut a, mut da) = (vec![0.0; n], vec![0.0; n]);
        self.outputs_into(lo, hi, &mut a, &mut da);
        (a, da)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::{Edge, NodeId};

    fn pair(phi: f64) -> Oscillators {
        let net = OscillatorNetwork::new(2, vec![Edge { from: NodeId(0), to: NodeId(1) }]).unwrap();
        let drive = Drive { alpha: vec![0.1; 2], beta: vec![0.0; 2], phi: vec![phi], omega: 3.0 };
        Oscillators::new(Arc::new(net), DEFAULT_GAIN, drive)
    }

    /// Eq. (1): the phase difference of two elements follows `phi + (d0 - phi) exp(-2kt)`.
    #[test]
    fn two_elements_follow_the_closed_form() {
        let phi = 0.7;
        for dt in [1e-3, 1.0 / 240.0, 0.01, 0.05, 0.3f64] {
            let mut o = pair(phi);
            let d0 = -1.9;
            o.set_phases(&[0.4, 0.4 - d0]);
            let steps = (2.0 / dt).round() as usize;
            for s in 1..=steps {
                o.step(dt);
                let t = s as f64 * dt;
                let d = o.phases()[0] - o.phases()[1];
                let want = phi + (d0 - phi) * (-2.0 * DEFAULT_GAIN * t).exp();
                assert!((d - want).abs() < 1e-6, "dt {dt} t {t}: {d} vs {want}");
                // The mean phase advances at omega.
                let mean = (o.phases()[0] + o.phases()[1]) / 2.0;
                let want_mean = 0.4 - d0 / 2.0 + 3.0 * t;
                assert!((mean - want_mean).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn output_is_clamped_and_its_derivative_matches_finite_differences() {
        let mut o = pair(0.5);
        o.set_drive(Drive { alpha: vec![0.3; 2], beta: vec![0.2, 1.45], phi: vec![0.5], omega: 3.0 });
        o.set_phases(&[0.1, 1.3]);
        let (lo, hi) = (-1.5, 1.5);
        let (a0, da0) = o.outputs(lo, hi);
        assert!(a0[1] <= hi && (a0[1] - hi).abs() < 1e-12 && da0[1] == 0.0);
        let h = 1e-6;
        o.step(h);
        let (a1, _) = o.outputs(lo, hi);
        assert!(((a1[0] - a0[0]) / h - da0[0]).abs() < 1e-4);
    }
}
