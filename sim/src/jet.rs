//! Second-order jets: a value with its first and second time derivatives, so that
//! velocity and acceleration follow exactly (not by finite differences) from a pose.

use std::ops::{Add, Mul, Neg, Sub};

/// `v(t)`, `v'(t)` [unit/s] and `v''(t)` [unit/s^2] of a scalar function of time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Jet {
    pub v: f64,
    pub d: f64,
    pub dd: f64,
}

impl Jet {
    pub fn new(v: f64, d: f64, dd: f64) -> Self {
        Self { v, d, dd }
    }
    pub fn constant(v: f64) -> Self {
        Self { v, d: 0.0, dd: 0.0 }
    }
    pub fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Self {
            v: s,
            d: c * self.d,
            dd: c * self.dd - s * self.d * self.d,
        }
    }
    pub fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Self {
            v: c,
            d: -s * self.d,
            dd: -s * self.dd - c * self.d * self.d,
        }
    }
    pub fn scale(self, k: f64) -> Self {
        Self {
            v: self.v * k,
            d: self.d * k,
            dd: self.dd * k,
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet::new(self.v + o.v, self.d + o.d, self.dd + o.dd)
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet::new(self.v - o.v, self.d - o.d, self.dd - o.dd)
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d, -self.dd)
    }
}

impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet::new(
            self.v * o.v,
            self.d * o.v + self.v * o.d,
            self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        )
    }
}

/// Quintic Hermite interpolation on `u` in [0, 1] over a segment of `duration` \[s\]:
/// start value/rate/acceleration `a`, end `b` (rates per second). The result is C2 at
/// both ends and its jet is with respect to time.
pub(crate) fn hermite5(a: Jet, b: Jet, u: Jet, duration: f64) -> Jet {
    let t1 = duration;
    let t2 = duration * duration;
    let u2 = u * u;
    let u3 = u2 * u;
    let u4 = u3 * u;
    let u5 = u4 * u;
    let c = Jet::constant;
    let h0 = c(1.0) - u3.scale(10.0) + u4.scale(15.0) - u5.scale(6.0);
    let h1 = u - u3.scale(6.0) + u4.scale(8.0) - u5.scale(3.0);
    let h2 = u2.scale(0.5) - u3.scale(1.5) + u4.scale(1.5) - u5.scale(0.5);
    let h3 = u3.scale(0.5) - u4 + u5.scale(0.5);
    let h4 = u3.scale(-4.0) + u4.scale(7.0) - u5.scale(3.0);
    let h5 = u3.scale(10.0) - u4.scale(15.0) + u5.scale(6.0);
    h0.scale(a.v)
        + h1.scale(a.d * t1)
        + h2.scale(a.dd * t2)
        + h5.scale(b.v)
        + h4.scale(b.d * t1)
        + h3.scale(b.dd * t2)
}

/// The C2 bump `64 u^3 (1-u)^3`: 0 with zero rate and acceleration at both ends, 1 at u = 1/2.
pub(crate) fn bump(u: Jet) -> Jet {
    let w = Jet::constant(1.0) - u;
    let x = u * w;
    (x * x * x).scale(64.0)
}

/// The C3 bump `256 u^4 (1-u)^4`: 0 with zero rate, acceleration and jerk at both ends,
/// 1 at u = 1/2, second derivative -32 there.
pub(crate) fn bump4(u: Jet) -> Jet {
    let w = Jet::constant(1.0) - u;
    let x = u * w;
    let x2 = x * x;
    (x2 * x2).scale(256.0)
}

/// The normalised time jet of `t` \[s\] on a segment starting at `t0` of `duration` \[s\].
pub(crate) fn unit_time(t: f64, t0: f64, duration: f64) -> Jet {
    Jet::new((t - t0) / duration, 1.0 / duration, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_matches_end_conditions() {
        let a = Jet::new(1.0, -2.0, 3.0);
        let b = Jet::new(-0.5, 4.0, -1.0);
        let dur = 0.7;
        let s = hermite5(a, b, unit_time(0.0, 0.0, dur), dur);
        let e = hermite5(a, b, unit_time(dur, 0.0, dur), dur);
        for (x, y) in [(s, a), (e, b)] {
            assert!((x.v - y.v).abs() < 1e-12);
            assert!((x.d - y.d).abs() < 1e-12);
            assert!((x.dd - y.dd).abs() < 1e-10);
        }
    }

    #[test]
    fn jet_derivatives_match_finite_differences() {
        let f = |t: f64| {
            let x = Jet::new(t, 1.0, 0.0);
            (x * x).sin() * x.cos().scale(2.0) + bump(unit_time(t, 0.0, 2.0))
        };
        let (t, h) = (0.6, 1e-4);
        let c = f(t);
        let d = (f(t + h).v - f(t - h).v) / (2.0 * h);
        let dd = (f(t + h).v - 2.0 * c.v + f(t - h).v) / (h * h);
        assert!((c.d - d).abs() < 1e-6, "{} vs {d}", c.d);
        assert!((c.dd - dd).abs() < 1e-4, "{} vs {dd}", c.dd);
    }
}
