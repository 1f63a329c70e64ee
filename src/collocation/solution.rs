//! The result of a collocation solve and its interpolation between grid points.

// Index loops mirror the equations (i: state, k: variable, p: point).
#![allow(clippy::needless_range_loop)]

use super::{Guess, Method};
use crate::nlp::{Solution, SolverStatus};

/// A solved (or attempted) trajectory. Matrices are stored as OptimTraj does: one row per
/// state (or control), one column per point of `time`.
#[derive(Clone, Debug)]
pub struct OcpSolution {
    pub method: Method,
    pub segments: usize,
    /// Whether the segments are of equal length (else junctions split the grid,
    /// [`super::CollocationOptions::junctions`]).
    pub uniform: bool,
    /// Times of the points in seconds (nodes, and midpoints for Hermite–Simpson).
    pub time: Vec<f64>,
    pub state: Vec<Vec<f64>>,
    pub control: Vec<Vec<f64>>,
    /// The dynamics `f(t, x, u)` at every point.
    pub state_derivative: Vec<Vec<f64>>,
    /// Per segment, `Σ_i ∫ |x̃_i' − f_i(t, x̃, ũ)| dt` of the interpolant (Kelly 2017 §5.3):
    /// the local error estimate that mesh refinement reduces.
    pub segment_error: Vec<f64>,
    pub objective: f64,
    pub status: SolverStatus,
    pub iterations: usize,
    /// The NLP solution (primal–dual), for warm starts.
    pub nlp: Solution,
}

impl OcpSolution {
    /// Indices into `time` of the segment ends (every point for the trapezoid, every second
    /// point for Hermite–Simpson).
    pub fn node_indices(&self) -> Vec<usize> {
        let stride = match self.method {
            Method::Trapezoidal => 1,
            Method::HermiteSimpson => 2,
        };
        (0..=self.segments).map(|k| k * stride).collect()
    }

    /// Largest segment error.
    pub fn max_segment_error(&self) -> f64 {
        self.segment_error.iter().fold(0.0, |a, &b| a.max(b))
    }

    /// Segment index and local time `τ ∈ [0, h]` of `t` (clamped to the horizon).
    fn locate(&self, t: f64) -> (usize, f64, f64) {
        let nodes = self.node_indices();
        let t0 = self.time[0];
        let tf = self.time[self.time.len() - 1];
        let t = t.clamp(t0, tf);
        if !self.uniform {
            let k = nodes.partition_point(|&i| self.time[i] <= t).saturating_sub(1).min(self.segments - 1);
            return (k, t - self.time[nodes[k]], self.time[nodes[k + 1]] - self.time[nodes[k]]);
        }
        let h = (tf - t0) / self.segments as f64;
        let k = (((t - t0) / h).floor() as usize).min(self.segments - 1);
        (k, t - self.time[nodes[k]], h)
    }

    /// State and control at time `t` (seconds): the method's own interpolants, Kelly (2017)
    /// Eq. 3.9–3.10 for the trapezoid (quadratic state, linear control) and Eq. 4.9–4.10 for
    /// Hermite–Simpson (cubic state, quadratic control).
    pub fn interpolate(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let (k, tau, h) = self.locate(t);
        let s = tau / h;
        let nx = self.state.len();
        let mut x = vec![0.0; nx];
        let mut u = vec![0.0; self.control.len()];
        match self.method {
            Method::Trapezoidal => {
                for i in 0..nx {
                    let (fl, fr) = (self.state_derivative[i][k], self.state_derivative[i][k + 1]);
                    x[i] = self.state[i][k] + fl * tau + (fr - fl) * tau * tau / (2.0 * h);
                }
                for (j, uj) in u.iter_mut().enumerate() {
                    *uj = self.control[j][k] + s * (self.control[j][k + 1] - self.control[j][k]);
                }
            }
            Method::HermiteSimpson => {
                let (l, m, r) = (2 * k, 2 * k + 1, 2 * k + 2);
                for i in 0..nx {
                    let f = &self.state_derivative[i];
                    x[i] = self.state[i][l]
                        + f[l] * tau
                        + 0.5 * (-3.0 * f[l] + 4.0 * f[m] - f[r]) * tau * tau / h
                        + (2.0 * f[l] - 4.0 * f[m] + 2.0 * f[r]) * tau.powi(3) / (3.0 * h * h);
                }
                for (j, uj) in u.iter_mut().enumerate() {
                    let c = &self.control[j];
                    // Quadratic through (0, c_l), (1/2, c_m), (1, c_r).
                    *uj = 2.0 * (s - 0.5) * (s - 1.0) * c[l] - 4.0 * s * (s - 1.0) * c[m] + 2.0 * s * (s - 0.5) * c[r];
                }
            }
        }
        (x, u)
    }

    /// Derivative of the state interpolant at `t` (the collocated dynamics, interpolated).
    pub fn state_derivative_at(&self, t: f64) -> Vec<f64> {
        let (k, tau, h) = self.locate(t);
        let nx = self.state.len();
        (0..nx)
            .map(|i| {
                let f = &self.state_derivative[i];
                match self.method {
                    Method::Trapezoidal => f[k] + (f[k + 1] - f[k]) * tau / h,
                    Method::HermiteSimpson => {
                        let (l, m, r) = (2 * k, 2 * k + 1, 2 * k + 2);
                        f[l] + (-3.0 * f[l] + 4.0 * f[m] - f[r]) * tau / h
                            + (2.0 * f[l] - 4.0 * f[m] + 2.0 * f[r]) * tau * tau / (h * h)
                    }
                }
            })
            .collect()
    }

    /// This trajectory sampled at `n` uniform times through its interpolants, as a guess (for
    /// mesh refinement).
    pub fn as_guess(&self, n: usize) -> Guess {
        let n = n.max(2);
        let t0 = self.time[0];
        let tf = self.time[self.time.len() - 1];
        let time: Vec<f64> = (0..n).map(|q| t0 + (tf - t0) * q as f64 / (n - 1) as f64).collect();
        let mut state = vec![Vec::with_capacity(n); self.state.len()];
        let mut control = vec![Vec::with_capacity(n); self.control.len()];
        for &t in &time {
            let (x, u) = self.interpolate(t);
            for (row, v) in state.iter_mut().zip(x) {
                row.push(v);
            }
            for (row, v) in control.iter_mut().zip(u) {
                row.push(v);
            }
        }
        Guess { time, state, control }
    }
}
