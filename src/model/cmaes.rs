//! CMA-ES as Hansen's tutorial gives it ("The CMA Evolution Strategy: A Tutorial", 2016,
//! Appendix A and its Table 1 defaults; SPEC 14): lambda = 4 + floor(3 ln N), mu = lambda / 2
//! log-weights, cumulation for C and sigma, rank-one and rank-mu updates, the h_sigma stall of
//! the rank-one path and cumulative step-size adaptation. It minimises a cost. Generation g's
//! samples are drawn from stream g of the seed, so the state below is all a run needs to go
//! on, and a resumed run draws what an uninterrupted one draws.

use super::rng::slot_rng;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The strategy's fixed parameters for dimension N (the tutorial's Table 1).
#[derive(Clone, Debug, PartialEq)]
pub struct Strategy {
    pub dimension: usize,
    pub lambda: usize,
    pub mu: usize,
    pub weights: Vec<f64>,
    pub mu_eff: f64,
    pub c_c: f64,
    pub c_sigma: f64,
    pub c_1: f64,
    pub c_mu: f64,
    pub d_sigma: f64,
    /// E||N(0, I)||.
    pub chi_n: f64,
}

impl Strategy {
    pub fn new(dimension: usize) -> Strategy {
        let n = dimension.max(1) as f64;
        let lambda = 4 + (3.0 * n.ln()).floor() as usize;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n);
        let c_sigma = (mu_eff + 2.0) / (n + mu_eff + 5.0);
        let c_1 = 2.0 / ((n + 1.3).powi(2) + mu_eff);
        let c_mu = (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((n + 2.0).powi(2) + mu_eff));
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (n + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let chi_n = n.sqrt() * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
        Strategy {
            dimension,
            lambda,
            mu,
            weights,
            mu_eff,
            c_c,
            c_sigma,
            c_1,
            c_mu,
            d_sigma,
            chi_n,
        }
    }
}

/// The distribution after some generations: the mean, the step size, the covariance matrix
/// (row-major) and the two evolution paths, and how many generations were told.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CmaState {
    pub mean: Vec<f64>,
    pub sigma: f64,
    pub covariance: Vec<f64>,
    pub path_c: Vec<f64>,
    pub path_sigma: Vec<f64>,
    pub generation: u64,
}

/// One generation's samples, in the order they were drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    pub points: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CmaError {
    #[error("CMA-ES was told {told} costs for {asked} samples")]
    Count { told: usize, asked: usize },
    #[error("a CMA-ES state of dimension {0} does not match its strategy's {1}")]
    Dimension(usize, usize),
}

/// CMA-ES on one seed: its strategy and its state.
#[derive(Clone, Debug, PartialEq)]
pub struct CmaEs {
    pub strategy: Strategy,
    pub state: CmaState,
    seed: u64,
}

impl CmaEs {
    /// A run from `mean` with step size `sigma`, C = I.
    pub fn new(mean: Vec<f64>, sigma: f64, seed: u64) -> CmaEs {
        let n = mean.len();
        let identity = DMatrix::<f64>::identity(n, n);
        CmaEs {
            strategy: Strategy::new(n),
            state: CmaState {
                mean,
                sigma,
                covariance: identity.transpose().as_slice().to_vec(),
                path_c: vec![0.0; n],
                path_sigma: vec![0.0; n],
                generation: 0,
            },
            seed,
        }
    }

    /// A run going on from `state`.
    pub fn resumed(state: CmaState, seed: u64) -> Result<CmaEs, CmaError> {
        let n = state.mean.len();
        let fits = state.covariance.len() == n * n && state.path_c.len() == n && state.path_sigma.len() == n;
        if !fits {
            return Err(CmaError::Dimension(state.covariance.len(), n * n));
        }
        Ok(CmaEs {
            strategy: Strategy::new(n),
            state,
            seed,
        })
    }

    fn covariance(&self) -> DMatrix<f64> {
        let n = self.state.mean.len();
        DMatrix::from_row_slice(n, n, &self.state.covariance)
    }

    /// B and D of C = B D^2 B^T (eigenvalues clamped at 0 against rounding).
    fn decomposed(&self) -> (DMatrix<f64>, DVector<f64>) {
        let eigen = SymmetricEigen::new(self.covariance());
        let d = eigen.eigenvalues.map(|v| v.max(0.0).sqrt());
        (eigen.eigenvectors, d)
    }

    /// This generation's lambda samples, m + sigma B D z with z drawn from stream
    /// `generation` of the seed.
    pub fn ask(&self) -> Samples {
        let n = self.state.mean.len();
        let (b, d) = self.decomposed();
        let mut rng = slot_rng(self.seed, self.state.generation as usize);
        let mean = DVector::from_column_slice(&self.state.mean);
        let points = (0..self.strategy.lambda)
            .map(|_| {
                let z = DVector::from_fn(n, |_, _| StandardNormal.sample(&mut rng));
                let y = &b * z.component_mul(&d);
                (&mean + y * self.state.sigma).as_slice().to_vec()
            })
            .collect();
        Samples { points }
    }

    /// The update from this generation's samples and their costs (lower is better; ties go
    /// to the earlier sample).
    pub fn tell(&mut self, samples: &Samples, costs: &[f64]) -> Result<(), CmaError> {
        let s = &self.strategy;
        if costs.len() != samples.points.len() || costs.len() < s.mu {
            return Err(CmaError::Count {
                told: costs.len(),
                asked: samples.points.len(),
            });
        }
        let n = self.state.mean.len();
        let mut order: Vec<usize> = (0..costs.len()).collect();
        order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]).then(a.cmp(&b)));
        let old = DVector::from_column_slice(&self.state.mean);
        let sigma = self.state.sigma;
        let steps: Vec<DVector<f64>> = order[..s.mu]
            .iter()
            .map(|&k| (DVector::from_column_slice(&samples.points[k]) - &old) / sigma)
            .collect();
        let y_w = steps
            .iter()
            .zip(&s.weights)
            .fold(DVector::zeros(n), |acc, (y, w)| acc + y * *w);
        let (b, d) = self.decomposed();
        let inv_sqrt =
            &b * DMatrix::from_diagonal(&d.map(|v| if v > 0.0 { 1.0 / v } else { 0.0 })) * b.transpose();
        let p_sigma = DVector::from_column_slice(&self.state.path_sigma) * (1.0 - s.c_sigma)
            + &inv_sqrt * &y_w * (s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff).sqrt();
        let g = (self.state.generation + 1) as f64;
        let stall = p_sigma.norm() / (1.0 - (1.0 - s.c_sigma).powf(2.0 * g)).sqrt() / s.chi_n;
        let h_sigma = if stall < 1.4 + 2.0 / (n as f64 + 1.0) {
            1.0
        } else {
            0.0
        };
        let p_c = DVector::from_column_slice(&self.state.path_c) * (1.0 - s.c_c)
            + &y_w * (h_sigma * (s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt());
        let delta = (1.0 - h_sigma) * s.c_c * (2.0 - s.c_c);
        let rank_mu = steps
            .iter()
            .zip(&s.weights)
            .fold(DMatrix::zeros(n, n), |acc, (y, w)| acc + y * y.transpose() * *w);
        let c = self.covariance() * (1.0 - s.c_1 - s.c_mu)
            + (&p_c * p_c.transpose() + self.covariance() * delta) * s.c_1
            + rank_mu * s.c_mu;
        let c = (&c + c.transpose()) * 0.5;
        self.state.mean = (&old + &y_w * sigma).as_slice().to_vec();
        self.state.sigma = sigma * ((s.c_sigma / s.d_sigma) * (p_sigma.norm() / s.chi_n - 1.0)).exp();
        self.state.covariance = c.transpose().as_slice().to_vec();
        self.state.path_c = p_c.as_slice().to_vec();
        self.state.path_sigma = p_sigma.as_slice().to_vec();
        self.state.generation += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_tutorials_for_ten_dimensions() {
        let s = Strategy::new(10);
        assert_eq!((s.lambda, s.mu), (10, 5));
        assert!((s.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(s.weights.windows(2).all(|w| w[0] > w[1]));
        // mu_eff of lambda = 10's log-weights is 3.17 (the tutorial: about lambda / 4).
        assert!((s.mu_eff - 3.1672).abs() < 1e-3, "{}", s.mu_eff);
    }

    #[test]
    fn a_state_goes_on_as_it_would_have() {
        let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
        let mut whole = CmaEs::new(vec![1.0; 4], 0.5, 7);
        let mut parts = CmaEs::new(vec![1.0; 4], 0.5, 7);
        for g in 0..6 {
            let samples = whole.ask();
            let costs: Vec<f64> = samples.points.iter().map(|x| sphere(x)).collect();
            whole.tell(&samples, &costs).unwrap();
            if g == 2 {
                let text = ron::to_string(&parts.state).unwrap();
                parts = CmaEs::resumed(ron::from_str(&text).unwrap(), 7).unwrap();
            }
            let samples = parts.ask();
            let costs: Vec<f64> = samples.points.iter().map(|x| sphere(x)).collect();
            parts.tell(&samples, &costs).unwrap();
        }
        assert_eq!(whole, parts);
    }
}
