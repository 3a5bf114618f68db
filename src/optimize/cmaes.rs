//! CMA-ES, the (μ/μ_w, λ) evolution strategy with covariance matrix
//! adaptation, as N. Hansen writes it in "The CMA Evolution Strategy: A
//! Tutorial" (arXiv:1604.00772, Table 1 and Fig. 7), the algorithm pycma
//! implements. Positive recombination weights only (the tutorial's
//! default before active CMA), rank-one and rank-μ updates, cumulative
//! step-size adaptation with the h_σ stall, and C = B D² Bᵀ from nalgebra's
//! `SymmetricEigen` every generation (the searches here have few
//! dimensions; the evaluations cost far more than the decomposition).
//!
//! Written here on the nalgebra that rapier already brings rather than
//! taken from the `cmaes` crate: that crate pulls a second nalgebra (0.33)
//! and rand 0.8 beside rapier's nalgebra 0.35, and its sampling could not
//! be pinned to the deterministic generator of [`super::rng`].
//!
//! The strategy works in any coordinates; [`super::bounds`] maps them into
//! the box of the parameters.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::rng::Rng;

/// The strategy parameters of Hansen's Table 1 for dimension n and population λ.
#[derive(Clone, Debug)]
struct Strategy {
    /// w_1 ≥ … ≥ w_μ > 0, Σ w = 1.
    weights: Vec<f64>,
    /// μ_eff = 1 / Σ w².
    mu_eff: f64,
    /// c_σ, d_σ: cumulation and damping of the step size.
    c_sigma: f64,
    d_sigma: f64,
    /// c_c: cumulation of the rank-one path.
    c_c: f64,
    /// c_1, c_μ: learning rates of the rank-one and rank-μ updates.
    c_1: f64,
    c_mu: f64,
    /// E‖N(0, I)‖.
    chi_n: f64,
}

impl Strategy {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        Self {
            d_sigma: 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma,
            c_c: (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf),
            c_mu: (1.0 - c_1)
                .min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff)),
            chi_n: nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
            weights,
            mu_eff,
            c_sigma,
            c_1,
        }
    }
}

/// The default population λ = 4 + ⌊3 ln n⌋ (Hansen, Table 1).
pub fn default_population(n: usize) -> usize {
    4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
}

/// One CMA-ES run: ask for a generation, evaluate it, tell the ranking.
#[derive(Clone, Debug)]
pub struct Cmaes {
    strategy: Strategy,
    lambda: usize,
    mean: DVector<f64>,
    sigma: f64,
    cov: DMatrix<f64>,
    /// C = B D² Bᵀ: B's columns are the eigenvectors, D the root eigenvalues.
    b: DMatrix<f64>,
    d: DVector<f64>,
    p_sigma: DVector<f64>,
    p_c: DVector<f64>,
    generation: usize,
}

impl Cmaes {
    /// A run from `mean` with step size `sigma` and population `lambda`
    /// (≥ 2), C = I.
    pub fn new(mean: DVector<f64>, sigma: f64, lambda: usize) -> Self {
        let n = mean.len();
        let lambda = lambda.max(2);
        Self {
            strategy: Strategy::new(n, lambda),
            lambda,
            sigma,
            cov: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            mean,
            generation: 0,
        }
    }

    /// λ.
    pub fn population(&self) -> usize {
        self.lambda
    }

    /// The current step size σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The largest standard deviation of a coordinate, σ √max C_ii: the
    /// run has converged when it is below the resolution anyone needs.
    pub fn spread(&self) -> f64 {
        self.sigma * self.cov.diagonal().max().sqrt()
    }

    /// A generation: λ samples m + σ B D z, z ~ N(0, I), drawn in order.
    pub fn ask(&self, rng: &mut Rng) -> Vec<DVector<f64>> {
        let n = self.mean.len();
        (0..self.lambda)
            .map(|_| {
                let z = DVector::from_fn(n, |_, _| rng.normal());
                &self.mean + (&self.b * z.component_mul(&self.d)) * self.sigma
            })
            .collect()
    }

    /// Updates mean, paths, C and σ from a generation `samples` and its
    /// ranking `order` (indices into `samples`, best first).
    pub fn tell(&mut self, samples: &[DVector<f64>], order: &[usize]) {
        let s = &self.strategy;
        let n = self.mean.len() as f64;
        let ys: Vec<DVector<f64>> = order
            .iter()
            .take(s.weights.len())
            .map(|&i| (&samples[i] - &self.mean) / self.sigma)
            .collect();
        let step = ys
            .iter()
            .zip(&s.weights)
            .fold(DVector::zeros(self.mean.len()), |acc, (y, w)| acc + y * *w);
        self.mean += &step * self.sigma;
        // C^{-1/2} y = B D⁻¹ Bᵀ y.
        let whitened = &self.b * (self.b.transpose() * &step).component_div(&self.d);
        self.p_sigma = &self.p_sigma * (1.0 - s.c_sigma)
            + whitened * (s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff).sqrt();
        self.generation += 1;
        let decay = 1.0 - (1.0 - s.c_sigma).powi(2 * self.generation as i32);
        let norm = self.p_sigma.norm();
        let h_sigma = norm / decay.sqrt() < (1.4 + 2.0 / (n + 1.0)) * s.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        self.p_c =
            &self.p_c * (1.0 - s.c_c) + &step * (h * (s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt());
        let stall = (1.0 - h) * s.c_c * (2.0 - s.c_c);
        let rank_mu = ys
            .iter()
            .zip(&s.weights)
            .fold(DMatrix::zeros(ys[0].len(), ys[0].len()), |acc, (y, w)| {
                acc + y * y.transpose() * *w
            });
        self.cov = &self.cov * (1.0 + s.c_1 * stall - s.c_1 - s.c_mu)
            + &self.p_c * self.p_c.transpose() * s.c_1
            + rank_mu * s.c_mu;
        self.sigma *= ((s.c_sigma / s.d_sigma) * (norm / s.chi_n - 1.0)).exp();
        self.decompose();
    }

    /// B and D from C, symmetrised first against rounding; eigenvalues
    /// floored at a tiny positive value so that D⁻¹ exists.
    fn decompose(&mut self) {
        self.cov = (&self.cov + self.cov.transpose()) * 0.5;
        let eigen = SymmetricEigen::new(self.cov.clone());
        self.d = eigen.eigenvalues.map(|v| v.max(1e-300).sqrt());
        self.b = eigen.eigenvectors;
    }
}
