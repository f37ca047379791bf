//! The rotors' first-order lag, as the plant applies it and the controller models it.

use nalgebra::Vector4;

/// Closer to the target than this [N], the lag lands on it.
pub const LAG_SNAP: f64 = 1e-12;

/// One step of a first-order lag towards `target`, with `a` = 1 - exp(-h / tau) for a target
/// held over the step h (exact). Within LAG_SNAP of the target it lands on it: an exponential
/// approach to 0 (a stopped rotor) otherwise ends in a subnormal number that stays there (a x
/// rounds to 0 below half its last digit), and every operation on subnormals is about a hundred
/// times slower (a tick of the reconfigured controller took 0.85 us instead of 0.4).
pub fn lag_towards(x: &Vector4<f64>, target: &Vector4<f64>, a: f64) -> Vector4<f64> {
    Vector4::from_fn(|i, _| {
        let next = x[i] + (target[i] - x[i]) * a;
        if (next - target[i]).abs() <= LAG_SNAP {
            target[i]
        } else {
            next
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lag_towards_zero_ends_on_zero_not_on_a_subnormal() {
        let a = 1.0 - (-1e-3f64 / 0.02).exp();
        let mut x = Vector4::new(3.0, 1.0, 0.5, 2.0);
        let target = Vector4::new(0.0, 1.0, 0.0, 2.5);
        for _ in 0..100_000 {
            x = lag_towards(&x, &target, a);
        }
        assert_eq!(x, target);
        // Without the snap the same recursion sticks at a subnormal.
        let mut y = 3.0f64;
        for _ in 0..100_000 {
            y += (0.0 - y) * a;
        }
        assert!(y > 0.0 && !y.is_normal(), "{y}");
    }
}
