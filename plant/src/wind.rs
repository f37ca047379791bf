//! The air the rigid body flies in (docs/wind.md): a mean wind with the MIL-F-8785C shear
//! profile if asked, Dryden continuous turbulence of MIL-F-8785C / MIL-HDBK-1797 for low
//! altitude, a discrete 1-cosine gust, and a world-frame wind input, summed at the vehicle.
//!
//! The turbulence is a frozen field that the vehicle crosses at the advection speed: its speed
//! relative to the mean wind, never below `advection_min_speed` (hover in calm air would
//! otherwise freeze it). Each component is discretised exactly over the distance crossed in a
//! sub-step, so its variance and correlation are those of the specification whatever the step
//! and the speed. The gust travels past the vehicle at the same speed.

use nalgebra::Vector3;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::sim::Environment;
use quad_model::{k, norm, Real};

/// One foot [m]
pub const FT: f64 = 0.3048;
/// One knot [m/s]
pub const KNOT: f64 = 1852.0 / 3600.0;
/// The reference height of W20 and of the shear profile, 20 ft [m]
pub const H_REF: f64 = 20.0 * FT;
/// The altitudes the low-altitude models hold for, 3 ft to 1000 ft [m]: the wind and the
/// turbulence are those of the nearest bound outside (the vehicle on the ground sees 3 ft).
pub const H_MIN: f64 = 3.0 * FT;
pub const H_MAX: f64 = 1000.0 * FT;
/// W20 of the light, moderate and severe turbulence of MIL-F-8785C [m/s]
pub const W20_LIGHT: f64 = 15.0 * KNOT;
pub const W20_MODERATE: f64 = 30.0 * KNOT;
pub const W20_SEVERE: f64 = 45.0 * KNOT;

/// The intensities sigma_u, sigma_v, sigma_w [m/s] and scale lengths L_u, L_v, L_w [m] of the
/// low-altitude Dryden model (MIL-F-8785C) at altitude `h` [m] for the wind `w20` [m/s] at 20 ft.
pub fn dryden_low_altitude<T: Real>(h: T, w20: f64) -> (Vector3<T>, Vector3<T>) {
    let h = h.clamp(k(H_MIN), k(H_MAX));
    let kh = k::<T>(0.177) + k::<T>(0.000823) * (h / k(FT));
    let sigma_w = k::<T>(0.1 * w20);
    let sigma_u = sigma_w / kh.powf(k(0.4));
    let l_u = h / kh.powf(k(1.2));
    (Vector3::new(sigma_u, sigma_u, sigma_w), Vector3::new(l_u, l_u, h))
}

/// sum_{k >= m} x^k / k! for x >= 0, accurate where 1 - e^-x (1 + x + ...) would cancel.
fn exp_tail(m: u32, x: f64) -> f64 {
    if x < 1.0 {
        let mut term = 1.0;
        for k in 1..=m {
            term *= x / k as f64;
        }
        let (mut sum, mut k) = (0.0, m);
        while term > 1e-18 * sum || sum == 0.0 {
            sum += term;
            k += 1;
            term *= x / k as f64;
            if term == 0.0 {
                break;
            }
        }
        sum
    } else {
        let (mut partial, mut term) = (0.0, 1.0);
        for k in 0..m {
            partial += term;
            term *= x / (k + 1) as f64;
        }
        x.exp() - partial
    }
}

/// The longitudinal component over a distance of `d` scale lengths: a first-order Gauss-Markov
/// process of unit variance and correlation e^-d (the Dryden u spectrum), `n` a unit normal.
fn longitudinal_step(x: f64, d: f64, n: f64) -> f64 {
    (-d).exp() * x + (-(-2.0 * d).exp_m1()).sqrt() * n
}

/// The transverse components (v, w) over `d` scale lengths: the states of
/// (1 + sqrt(3) s) / (1 + s)^2 driven by unit white noise (x1' = -x1 + n, x2' = x1 - x2), whose
/// output sqrt(3) x1 + (1 - sqrt(3)) x2 has unit variance and correlation e^-d (1 - d/2) (the
/// Dryden v and w spectra). Exact: the transition e^-d [[1, 0], [d, 1]] and the covariance of
/// the noise over the step, drawn through its Cholesky factor from `n1`, `n2`.
fn transverse_step(x: [f64; 2], d: f64, n1: f64, n2: f64) -> [f64; 2] {
    if d <= 0.0 {
        return x;
    }
    let e = (-d).exp();
    let e2 = (-2.0 * d).exp();
    let q11 = e2 * exp_tail(1, 2.0 * d) / 2.0;
    let q12 = e2 * exp_tail(2, 2.0 * d) / 4.0;
    let q22 = e2 * exp_tail(3, 2.0 * d) / 4.0;
    let l11 = q11.sqrt();
    let l21 = q12 / l11;
    let l22 = (q22 - l21 * l21).max(0.0).sqrt();
    [e * x[0] + l11 * n1, e * (d * x[0] + x[1]) + l21 * n1 + l22 * n2]
}

fn transverse_output(x: [f64; 2]) -> f64 {
    let s3 = 3f64.sqrt();
    s3 * x[0] + (1.0 - s3) * x[1]
}

/// The horizontal unit vector a wind "from" azimuth `from` (about +z from +x) blows towards.
fn towards(from: f64) -> Vector3<f64> {
    let (s, c) = from.sin_cos();
    Vector3::new(-c, -s, 0.0)
}

/// The wind model's settings and state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wind {
    env: Environment,
    rng: ChaCha8Rng,
    /// The turbulence's unit-variance states: u, then v's two, then w's two.
    turb: [f64; 5],
    /// The distance the gust has travelled past the vehicle since it started [m]
    gust_s: f64,
    /// The world-frame wind input [m/s], held over a step (a user's own wind model)
    pub input: Vector3<f64>,
}

impl Wind {
    /// The turbulence draws from its own stream of `seed` (the sensor noise keeps stream 0, so
    /// turning the turbulence on leaves the noise as it was), starting stationary.
    pub fn new(env: &Environment, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        let mut w = Wind { env: *env, rng, turb: [0.0; 5], gust_s: 0.0, input: Vector3::zeros() };
        if w.turbulent() {
            let n: [f64; 5] = std::array::from_fn(|_| StandardNormal.sample(&mut w.rng));
            // The stationary covariance of the transverse states is [[1/2, 1/4], [1/4, 1/4]].
            let (a, b, c) = (0.5f64.sqrt(), 2f64.sqrt() / 4.0, 0.125f64.sqrt());
            w.turb = [n[0], a * n[1], b * n[1] + c * n[2], a * n[3], b * n[3] + c * n[4]];
        }
        w
    }

    /// Dryden turbulence is on (a sampled process: Co-Simulation only).
    pub fn is_turbulent(&self) -> bool {
        self.turbulent()
    }
    /// A gust is configured.
    pub fn is_gusty(&self) -> bool {
        self.gusty()
    }
    /// When the gust starts, since the start [s].
    pub fn gust_start(&self) -> f64 {
        self.env.gust_start
    }
    /// The distance the gust has travelled past the vehicle [m] (a continuous state in Model
    /// Exchange).
    pub fn gust_distance(&self) -> f64 {
        self.gust_s
    }
    pub fn set_gust_distance(&mut self, s: f64) {
        self.gust_s = s;
    }

    fn turbulent(&self) -> bool {
        self.env.turbulence_w20 > 0.0
    }

    fn gusty(&self) -> bool {
        self.env.gust_amplitude != 0.0
    }

    /// The mean wind at altitude `h` [m/s, world].
    pub fn mean<T: Real>(&self, h: T) -> Vector3<T> {
        let e = &self.env;
        let speed = if e.wind_shear {
            let h = h.clamp(k(H_MIN), k(H_MAX));
            k::<T>(e.wind_speed) * (h / k(e.wind_z0)).ln() / k((H_REF / e.wind_z0).ln())
        } else {
            k(e.wind_speed)
        };
        towards(e.wind_from).cast::<T>() * speed
    }

    /// The turbulence at altitude `h` [m/s, world]: u along the mean wind's direction, v
    /// across it, w up.
    pub fn turbulence<T: Real>(&self, h: T) -> Vector3<T> {
        if !self.turbulent() {
            return Vector3::zeros();
        }
        let (sigma, _) = dryden_low_altitude(h, self.env.turbulence_w20);
        let eu = towards(self.env.wind_from);
        let ev = Vector3::z().cross(&eu);
        let t = &self.turb;
        eu.cast::<T>() * (sigma[0] * k(t[0]))
            + ev.cast::<T>() * (sigma[1] * k(transverse_output([t[1], t[2]])))
            + Vector3::z() * (sigma[2] * k(transverse_output([t[3], t[4]])))
    }

    /// The gust's 1-cosine profile at `s` metres past its start: up over gust_length, held over
    /// gust_hold (for ever if negative, MIL-F-8785C's form), down over gust_length.
    pub fn gust_profile<T: Real>(&self, s: T) -> T {
        let (a, d, hold) = (self.env.gust_amplitude, self.env.gust_length, self.env.gust_hold);
        let (pi, half_a) = (k::<T>(std::f64::consts::PI), k::<T>(0.5 * a));
        if s <= T::zero() {
            T::zero()
        } else if s < k(d) {
            half_a * (T::one() - (pi * s / k(d)).cos())
        } else if hold < 0.0 || s < k(d + hold) {
            k(a)
        } else if s < k(2.0 * d + hold) {
            half_a * (T::one() + (pi * (s - k(d) - k(hold)) / k(d)).cos())
        } else {
            T::zero()
        }
    }

    /// The gust now [m/s, world].
    pub fn gust(&self) -> Vector3<f64> {
        self.gust_at(self.gust_s)
    }

    /// The gust `s` metres past its start [m/s, world].
    pub fn gust_at<T: Real>(&self, s: T) -> Vector3<T> {
        if !self.gusty() {
            return Vector3::zeros();
        }
        let (se, ce) = self.env.gust_elevation.sin_cos();
        (towards(self.env.gust_from) * ce + Vector3::z() * se).cast::<T>() * self.gust_profile(s)
    }

    /// The wind at a vehicle at `pos` [m/s, world]. Only the parts configured are summed, so
    /// in still air it is exactly zero (and the drag's v - wind is v to the bit).
    pub fn at(&self, pos: &Vector3<f64>) -> Vector3<f64> {
        self.at_with(pos, &self.input)
    }

    /// The same with the wind input `input` in place of the one held.
    pub fn at_with(&self, pos: &Vector3<f64>, input: &Vector3<f64>) -> Vector3<f64> {
        self.at_gust(pos, input, self.gust_s)
    }

    /// The same with the gust `gust_s` metres past its start.
    pub fn at_gust<T: Real>(&self, pos: &Vector3<T>, input: &Vector3<T>, gust_s: T) -> Vector3<T> {
        let mut w = Vector3::zeros();
        if self.env.wind_speed != 0.0 {
            w += self.mean(pos[2]);
        }
        if self.turbulent() {
            w += self.turbulence(pos[2]);
        }
        if self.gusty() {
            w += self.gust_at(gust_s);
        }
        w + input
    }

    /// The speed at which a vehicle at `pos` moving at `vel` crosses the frozen field [m/s].
    pub fn advection_speed<T: Real>(&self, pos: &Vector3<T>, vel: &Vector3<T>) -> T {
        norm(&(vel - self.mean(pos[2]))).max(k(self.env.advection_min_speed))
    }

    /// Advances the turbulence and the gust over a sub-step of `h` from time `t` since the
    /// start, with the vehicle's position and velocity at its start.
    pub fn advance(&mut self, pos: &Vector3<f64>, vel: &Vector3<f64>, t: f64, h: f64) {
        if !(self.turbulent() || self.gusty()) {
            return;
        }
        let ds = self.advection_speed(pos, vel) * h;
        if self.gusty() && t >= self.env.gust_start - 1e-6 * h {
            self.gust_s += ds;
        }
        if self.turbulent() {
            let (_, l) = dryden_low_altitude(pos[2], self.env.turbulence_w20);
            let n: [f64; 5] = std::array::from_fn(|_| StandardNormal.sample(&mut self.rng));
            let t = &mut self.turb;
            t[0] = longitudinal_step(t[0], ds / l[0], n[0]);
            [t[1], t[2]] = transverse_step([t[1], t[2]], ds / l[1], n[1], n[2]);
            [t[3], t[4]] = transverse_step([t[3], t[4]], ds / l[2], n[3], n[4]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env() -> Environment {
        Environment::default()
    }

    /// `n` samples of the turbulence's u, v, w components at 5 m, one a metre apart (a mean wind
    /// of 10 m/s past a vehicle at rest, 0.1 s steps: the discretisation is exact at any step).
    fn samples(n: usize, seed: u64) -> [Vec<f64>; 3] {
        let e = Environment { wind_speed: 10.0, wind_from: 0.7, turbulence_w20: W20_MODERATE, ..env() };
        let mut w = Wind::new(&e, seed);
        let (pos, vel) = (Vector3::new(3.0, -2.0, 5.0), Vector3::zeros());
        assert_eq!(w.advection_speed(&pos, &vel), 10.0);
        let eu = towards(0.7);
        let ev = Vector3::z().cross(&eu);
        let mut out = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
        for k in 0..n {
            let t = w.turbulence(pos[2]);
            out[0].push(t.dot(&eu));
            out[1].push(t.dot(&ev));
            out[2].push(t[2]);
            w.advance(&pos, &vel, k as f64 * 0.1, 0.1);
        }
        out
    }

    fn std_dev(x: &[f64]) -> f64 {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
    }

    /// The sample autocorrelation at lag `k`.
    fn autocorrelation(x: &[f64], k: usize) -> f64 {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let c = |k: usize| x.iter().zip(&x[k..]).map(|(a, b)| (a - m) * (b - m)).sum::<f64>() / (x.len() - k) as f64;
        c(k) / c(0)
    }

    /// The scale length L whose correlation `rho(xi / L)` is the sample's at the lag `xi` [m]
    /// (bisection: rho falls with xi / L).
    fn scale_length(rho: impl Fn(f64) -> f64, measured: f64, xi: f64) -> f64 {
        let (mut lo, mut hi) = (xi / 20.0, xi * 20.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if rho(xi / mid) < measured {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn the_turbulence_has_the_intensities_and_scale_lengths_of_the_specification() {
        // 1000 km of turbulence: 27,000 longitudinal scale lengths, 200,000 vertical ones.
        let x = samples(1_000_000, 11);
        let (sigma, l) = dryden_low_altitude(5.0f64, W20_MODERATE);
        let longitudinal = |d: f64| (-d).exp();
        let transverse = |d: f64| (-d).exp() * (1.0 - d / 2.0);
        for (i, name) in ["u", "v", "w"].iter().enumerate() {
            let s = std_dev(&x[i]);
            assert!((s / sigma[i] - 1.0).abs() < 0.05, "sigma_{name} = {s}, specified {}", sigma[i]);
            // The correlation at a lag of about one scale length gives the length back.
            let lag = l[i].round() as usize;
            let rho = autocorrelation(&x[i], lag);
            let fit = scale_length(if i == 0 { longitudinal } else { transverse }, rho, lag as f64);
            println!("{name}: sigma {s:.4} m/s (specified {:.4}), L {fit:.3} m (specified {:.3})", sigma[i], l[i]);
            assert!((fit / l[i] - 1.0).abs() < 0.05, "L_{name} = {fit} m, specified {} m", l[i]);
            // The shape too: u's correlation is no transverse one (the fit would differ).
            if i == 0 {
                let wrong = scale_length(transverse, rho, lag as f64);
                assert!((wrong / l[0] - 1.0).abs() > 0.2, "{wrong}");
            }
        }
        // The components are independent.
        let m = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
        let (mu, mw) = (m(&x[0]), m(&x[2]));
        let cov = x[0].iter().zip(&x[2]).map(|(a, b)| (a - mu) * (b - mw)).sum::<f64>() / x[0].len() as f64;
        assert!((cov / (sigma[0] * sigma[2])).abs() < 0.03, "u-w correlation {}", cov / (sigma[0] * sigma[2]));
    }

    #[test]
    fn the_turbulence_is_reproducible_and_seeded() {
        let (a, b, c) = (samples(2000, 5), samples(2000, 5), samples(2000, 6));
        assert!(a.iter().zip(&b).all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())));
        assert!(a[0].iter().zip(&c[0]).any(|(p, q)| p != q));
    }

    #[test]
    fn the_advection_speed_is_the_speed_through_the_mean_wind_with_a_floor() {
        let pos = Vector3::new(0.0, 0.0, 5.0);
        let calm = Wind::new(&Environment { turbulence_w20: W20_LIGHT, ..env() }, 1);
        assert_eq!(calm.advection_speed(&pos, &Vector3::zeros()), 1.0, "hover in calm air: the floor");
        assert_eq!(calm.advection_speed(&pos, &Vector3::new(0.0, 8.0, 0.0)), 8.0);
        // Flying at 8 m/s into a 3 m/s wind from ahead (+x), with the floor raised.
        let e = Environment { wind_speed: 3.0, advection_min_speed: 2.0, ..env() };
        let head = Wind::new(&e, 1);
        assert!((head.advection_speed(&pos, &Vector3::new(8.0f64, 0.0, 0.0)) - 11.0).abs() < 1e-12);
        assert!((head.advection_speed(&pos, &Vector3::new(-3.0f64, 0.0, 0.0)) - 2.0).abs() < 1e-12, "drifting");
    }

    #[test]
    fn the_mean_wind_and_its_shear_profile() {
        let e = Environment { wind_speed: 6.0, wind_from: std::f64::consts::FRAC_PI_2, ..env() };
        let w = Wind::new(&e, 1);
        assert!((w.mean(50.0) - Vector3::new(0.0, -6.0, 0.0)).norm() < 1e-12, "from +y, every altitude");
        let w = Wind::new(&Environment { wind_shear: true, ..e }, 1);
        assert!((w.mean(H_REF)[1] + 6.0).abs() < 1e-12, "W20 at 20 ft");
        let z0 = 0.15 * FT;
        let at = |h: f64| -6.0 * (h / z0).ln() / (H_REF / z0).ln();
        assert!((w.mean(2.0)[1] - at(2.0)).abs() < 1e-12 && (w.mean(100.0)[1] - at(100.0)).abs() < 1e-12);
        assert_eq!(w.mean(0.0), w.mean(H_MIN), "below 3 ft: the wind at 3 ft");
        assert!(w.mean(1.0)[1] > -6.0 && w.mean(1.0)[1] < 0.0);
    }

    #[test]
    fn the_gust_has_the_1_cosine_shape_and_travels_past_at_the_advection_speed() {
        let (amp, d, hold, start) = (3.0, 8.0, 4.0, 0.5);
        let e = Environment {
            wind_speed: 2.0,
            gust_amplitude: amp,
            gust_length: d,
            gust_hold: hold,
            gust_from: std::f64::consts::PI,
            gust_elevation: 0.3,
            gust_start: start,
            ..env()
        };
        let mut w = Wind::new(&e, 1);
        let (pos, vel) = (Vector3::new(0.0, 0.0, 5.0), Vector3::zeros());
        // At rest in a 2 m/s wind: the gust passes at 2 m/s.
        let h = 1e-3;
        let dir = Vector3::new(0.3f64.cos(), 0.0, 0.3f64.sin());
        let pi = std::f64::consts::PI;
        for k in 0..12_000 {
            let t = k as f64 * h;
            let s = 2.0 * (t - start).max(0.0);
            let want = if s < d {
                0.5 * amp * (1.0 - (pi * s / d).cos())
            } else if s < d + hold {
                amp
            } else if s < 2.0 * d + hold {
                0.5 * amp * (1.0 + (pi * (s - d - hold) / d).cos())
            } else {
                0.0
            };
            let g = w.gust();
            assert!((g - dir * want).norm() < 1e-9, "t = {t}: {g} vs {}", dir * want);
            assert!((w.at(&pos) - (g + w.mean(5.0))).norm() < 1e-12);
            w.advance(&pos, &vel, t, h);
        }
        // MIL-F-8785C's form holds the peak.
        let mut w = Wind::new(&Environment { gust_hold: -1.0, ..e }, 1);
        for k in 0..20_000 {
            w.advance(&pos, &vel, k as f64 * h, h);
        }
        assert!((w.gust().norm() - amp).abs() < 1e-12);
    }

    #[test]
    fn the_specification_at_5_m_in_moderate_turbulence() {
        let (sigma, l) = dryden_low_altitude(5.0f64, W20_MODERATE);
        assert!((sigma[2] - 1.543).abs() < 1e-3, "{sigma}");
        assert!((sigma[0] - 3.0).abs() < 0.01 && sigma[1] == sigma[0], "{sigma}");
        assert!((l[0] - 36.6).abs() < 0.1 && l[1] == l[0] && l[2] == 5.0, "{l}");
    }

    #[test]
    fn the_exponential_tails_agree_with_their_closed_forms() {
        for x in [1e-6f64, 1e-3, 0.3, 0.99, 1.0, 2.5, 40.0] {
            let closed = [x.exp() - 1.0, x.exp() - 1.0 - x, x.exp() - 1.0 - x - x * x / 2.0];
            for m in 1..=3 {
                let t = exp_tail(m, x);
                // The closed forms cancel for small x: compare with the leading term there.
                let want =
                    if x < 1e-2 { x.powi(m as i32) / (1..=m).product::<u32>() as f64 } else { closed[m as usize - 1] };
                let tol = if x < 1e-2 { x } else { 1e-12 };
                assert!((t - want).abs() <= tol * want, "m = {m}, x = {x}: {t} vs {want}");
            }
        }
    }

    #[test]
    fn the_transverse_noise_keeps_the_stationary_covariance() {
        // From the stationary covariance P, one step gives Phi P Phi^T + Q = P for any length.
        let p = nalgebra::Matrix2::new(0.5, 0.25, 0.25, 0.25);
        for d in [1e-7f64, 1e-4, 0.01, 0.5, 3.0, 30.0] {
            let e = (-d).exp();
            let phi = nalgebra::Matrix2::new(e, 0.0, d * e, e);
            let l = nalgebra::Matrix2::from_columns(&[
                nalgebra::Vector2::from(transverse_step([0.0, 0.0], d, 1.0, 0.0)),
                nalgebra::Vector2::from(transverse_step([0.0, 0.0], d, 0.0, 1.0)),
            ]);
            let next = phi * p * phi.transpose() + l * l.transpose();
            assert!((next - p).norm() < 1e-14, "d = {d}: {next}");
        }
    }
}
