//! Constant-velocity Kalman filter that measures position.
//!
//! State `x = [p; v]` with `D` position axes and `N = 2·D` entries (cv2d: D = 2, cv3d:
//! D = 3). Per axis, over a step of `dt` seconds:
//!
//! ```text
//! F = [1 dt; 0 1]                          p' = p + dt·v, v' = v
//! Q = q·[dt³/3 dt²/2; dt²/2 dt]            continuous white-noise acceleration, PSD q (m²/s³)
//! H = [1 0],  R = sigma²                   the position is measured
//! ```
//!
//! Axes are independent in F, Q, H, R; they couple only through an initial P (none here).

use nalgebra::{SMatrix, SVector};

/// One filter: the state estimate and its covariance.
#[derive(Clone, Debug, PartialEq)]
pub struct Cv<const D: usize, const N: usize> {
    pub x: SVector<f64, N>,
    pub p: SMatrix<f64, N, N>,
}

/// The innovation of a measurement against the predicted state.
#[derive(Clone, Debug, PartialEq)]
pub struct Innovation<const D: usize> {
    /// `y = z − H x`.
    pub y: SVector<f64, D>,
    /// `S = H P Hᵀ + R`.
    pub s: SMatrix<f64, D, D>,
}

impl<const D: usize> Innovation<D> {
    /// Squared Mahalanobis distance `yᵀ S⁻¹ y`; `None` when S is not positive definite.
    pub fn mahalanobis2(&self) -> Option<f64> {
        let chol = self.s.cholesky()?;
        Some(self.y.dot(&chol.solve(&self.y)))
    }
}

impl<const D: usize, const N: usize> Cv<D, N> {
    /// Evaluated when a filter is created: the state must be position then velocity.
    const SHAPE: () = assert!(N == 2 * D, "Cv<D, N> needs N = 2·D");

    /// At `position`, at rest, with std `pos_std` per position axis and `vel_std` per
    /// velocity axis (uncorrelated).
    pub fn new(position: [f64; D], pos_std: f64, vel_std: f64) -> Self {
        let () = Self::SHAPE;
        let mut x = SVector::<f64, N>::zeros();
        let mut p = SMatrix::<f64, N, N>::zeros();
        for i in 0..D {
            x[i] = position[i];
            p[(i, i)] = pos_std * pos_std;
            p[(D + i, D + i)] = vel_std * vel_std;
        }
        Cv { x, p }
    }

    /// `F` for a step of `dt`.
    pub fn transition(dt: f64) -> SMatrix<f64, N, N> {
        let mut f = SMatrix::<f64, N, N>::identity();
        for i in 0..D {
            f[(i, D + i)] = dt;
        }
        f
    }

    /// `Q` for a step of `dt` and acceleration PSD `q`.
    pub fn process_noise(dt: f64, q: f64) -> SMatrix<f64, N, N> {
        let mut m = SMatrix::<f64, N, N>::zeros();
        for i in 0..D {
            m[(i, i)] = q * dt.powi(3) / 3.0;
            m[(i, D + i)] = q * dt * dt / 2.0;
            m[(D + i, i)] = q * dt * dt / 2.0;
            m[(D + i, D + i)] = q * dt;
        }
        m
    }

    /// `H`: picks the position out of the state.
    pub fn observation() -> SMatrix<f64, D, N> {
        SMatrix::<f64, D, N>::from_fn(|r, c| if r == c { 1.0 } else { 0.0 })
    }

    pub fn predict(&mut self, dt: f64, q: f64) {
        let f = Self::transition(dt);
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + Self::process_noise(dt, q);
    }

    /// Innovation of position measurement `z` with noise std `sigma` per axis.
    pub fn innovation(&self, z: &SVector<f64, D>, sigma: f64) -> Innovation<D> {
        let h = Self::observation();
        let r = SMatrix::<f64, D, D>::identity() * (sigma * sigma);
        Innovation {
            y: z - h * self.x,
            s: h * self.p * h.transpose() + r,
        }
    }

    /// Measurement update; returns false (state unchanged) when S is singular.
    pub fn update(&mut self, z: &SVector<f64, D>, sigma: f64) -> bool {
        let h = Self::observation();
        let inn = self.innovation(z, sigma);
        let Some(chol) = inn.s.cholesky() else {
            return false;
        };
        // K = P Hᵀ S⁻¹, computed as (S⁻¹ H P)ᵀ since S and P are symmetric.
        let k: SMatrix<f64, N, D> = chol.solve(&(h * self.p)).transpose();
        self.x += k * inn.y;
        // Joseph form: stays symmetric positive semi-definite despite rounding.
        let i_kh = SMatrix::<f64, N, N>::identity() - k * h;
        let r = SMatrix::<f64, D, D>::identity() * (sigma * sigma);
        self.p = i_kh * self.p * i_kh.transpose() + k * r * k.transpose();
        true
    }

    pub fn position(&self) -> [f64; D] {
        std::array::from_fn(|i| self.x[i])
    }

    pub fn velocity(&self) -> [f64; D] {
        std::array::from_fn(|i| self.x[D + i])
    }

    /// Position std per axis: square roots of the diagonal of P.
    pub fn position_std(&self) -> [f64; D] {
        std::array::from_fn(|i| self.p[(i, i)].max(0.0).sqrt())
    }
}

pub type Cv2 = Cv<2, 4>;
pub type Cv3 = Cv<3, 6>;

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }

    /// One step by hand, per axis (x; y is identical with its own numbers):
    ///
    /// x₀ = [p 0, v 1], P₀ = I, dt = 1, q = 0.3, sigma = 0.5 (R = 0.25), z = 2.
    /// Predict: x = [1, 1]; F P₀ Fᵀ = [2 1; 1 1]; Q = 0.3·[1/3 1/2; 1/2 1] = [0.1 0.15; 0.15 0.3];
    ///          P = [2.1 1.15; 1.15 1.3].
    /// Update:  S = 2.1 + 0.25 = 2.35, y = 2 − 1 = 1, d² = 1/2.35 = 0.425531914…;
    ///          K = [2.1, 1.15]/2.35 = [0.893617…, 0.489361…];
    ///          x = [1.893617…, 1.489361…];
    ///          P = P − K S Kᵀ: p_pp = 2.1·0.25/2.35 = 0.223404…, p_pv = 1.15·0.25/2.35 = 0.122340…,
    ///          p_vv = 1.3 − 1.15²/2.35 = 0.737234….
    /// The y axis starts at p = 0, v = 0 and measures 0: it stays 0 with the same P block.
    #[test]
    fn one_step_matches_hand_computation() {
        let mut f = Cv2::new([0.0, 0.0], 1.0, 1.0);
        f.x[2] = 1.0; // vx
        f.predict(1.0, 0.3);
        assert_eq!(f.position(), [1.0, 0.0]);
        close(f.p[(0, 0)], 2.1);
        close(f.p[(0, 2)], 1.15);
        close(f.p[(2, 2)], 1.3);
        close(f.p[(0, 1)], 0.0);

        let z = Vector2::new(2.0, 0.0);
        let inn = f.innovation(&z, 0.5);
        close(inn.s[(0, 0)], 2.35);
        close(inn.s[(0, 1)], 0.0);
        close(inn.mahalanobis2().unwrap(), 1.0 / 2.35);

        assert!(f.update(&z, 0.5));
        close(f.x[0], 1.0 + 2.1 / 2.35);
        close(f.x[2], 1.0 + 1.15 / 2.35);
        close(f.x[0], 1.893_617_021_276_595_7);
        close(f.x[2], 1.489_361_702_127_659_6);
        close(f.x[1], 0.0);
        close(f.x[3], 0.0);
        for axis in [0, 1] {
            close(f.p[(axis, axis)], 0.525 / 2.35);
            close(f.p[(axis, axis + 2)], 0.2875 / 2.35);
            close(f.p[(axis + 2, axis)], 0.2875 / 2.35);
            close(f.p[(axis + 2, axis + 2)], 1.3 - 1.15 * 1.15 / 2.35);
        }
        close(f.p[(0, 0)], 0.223_404_255_319_148_9);
        close(f.p[(2, 2)], 0.737_234_042_553_191_5);
        close(f.p[(0, 1)], 0.0);
        close(f.position_std()[0], (0.525f64 / 2.35).sqrt());
    }

    #[test]
    fn cv3d_z_axis_follows_the_same_numbers() {
        let mut f = Cv3::new([0.0, 0.0, 0.0], 1.0, 1.0);
        f.x[5] = 1.0; // vz
        f.predict(1.0, 0.3);
        close(f.p[(2, 2)], 2.1);
        close(f.p[(2, 5)], 1.15);
        assert!(f.update(&Vector3::new(0.0, 0.0, 2.0), 0.5));
        close(f.x[2], 1.0 + 2.1 / 2.35);
        close(f.x[5], 1.0 + 1.15 / 2.35);
        close(f.p[(2, 2)], 0.525 / 2.35);
        close(f.x[0], 0.0);
    }

    #[test]
    fn q_zero_and_dt_zero_keep_the_state() {
        let mut f = Cv2::new([1.0, 2.0], 0.1, 2.0);
        let before = f.clone();
        f.predict(0.0, 0.01);
        assert_eq!(f, before);
        f.x[2] = 3.0;
        f.predict(0.5, 0.0);
        close(f.x[0], 2.5);
        // With q = 0 the covariance only shears: p_pp = 0.01 + 0.25·4.
        close(f.p[(0, 0)], 0.01 + 0.25 * 4.0);
    }

    #[test]
    fn repeated_measurements_shrink_the_covariance() {
        let mut f = Cv2::new([0.0, 0.0], 1.0, 1.0);
        for _ in 0..50 {
            f.predict(0.05, 0.01);
            f.update(&Vector2::new(0.0, 0.0), 0.1);
        }
        let std = f.position_std();
        assert!(std[0] < 0.1 && std[0] > 0.0, "{std:?}");
        assert!((f.p - f.p.transpose()).amax() < 1e-12);
    }
}
