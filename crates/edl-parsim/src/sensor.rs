//! Barometric trigger sensors: what a flight computer's altimeter sees, and when its
//! deployment logic fires ([`crate::Trigger::BarometricBelow`], [`crate::Trigger::AfterApogee`]).
//!
//! **Samples.** The sensor is read at t_k = t_arm + k·Δt, k = 0, 1, 2, … with Δt = 1/f
//! (`sample_rate_hz`), from the moment its stage is armed (release for the first stage): the
//! first sample is the state at arming. Each reading is the altitude of the trajectory (the
//! same height above the reference surface as `AltitudeBelow`, on the step's dense output)
//! plus Gaussian noise, r_k = h(t_k) + σ·z_k (σ = `noise_m`, z_k standard normal, independent).
//! The pressure altitude a real sensor reports from the US76 pressure is taken as the true
//! altitude: the trigger's error is its noise and lag, not an atmosphere mismatch.
//!
//! **Lag.** The readings pass a first-order low-pass filter of time constant τ (`lag_s`),
//! discretised exactly for a reading held over each sample interval (zero-order hold):
//!
//! ```text
//! y_0 = r_0,    y_k = y_{k−1} + a·(r_k − y_{k−1}),    a = 1 − exp(−Δt/τ)   (a = 1 for τ = 0)
//! ```
//!
//! On a steady descent r = h_0 − v·t the filter settles to y_k = r(t_k − d) with
//! d = Δt·(1 − a)/a = Δt·e^(−Δt/τ)/(1 − e^(−Δt/τ)) = τ − Δt/2 + O(Δt²/τ): the trigger comes
//! about τ late (tests/sensor.rs checks it against this closed form), plus at most one sample
//! interval for the first sample at or past the crossing.
//!
//! **Logic.** `BarometricBelow(altitude_m)` fires at the first sample with y_k ≤ altitude_m
//! (at once, at arming, if y_0 is already there). `AfterApogee(delay_s)` detects apogee at the
//! first sample k ≥ 1 with y_k < y_{k−1} (the first sample with descent, as the simplest
//! flight computers do: with noise and no lag it can come early, which is what a Monte Carlo of
//! σ shows) and fires `delay_s` later.
//!
//! **In the integration.** The samples of each accepted step (t_k in (t_start, t_end]) are taken
//! from [`edl_ode::EventSet::observe_step`], before the step's events are evaluated; once the
//! firing time t_f is known the event function is t_f − t, which falls through zero at t_f, so
//! the phase ends there to the event tolerance like any crossing. The step sequence is not
//! changed by the sensor. A case with an ideal sensor (σ = 0, τ = 0) fires within one sample
//! interval after `AltitudeBelow` at the same altitude.
//!
//! **Noise.** z_k come from a PCG-64 generator seeded with `seed` (rand_pcg's
//! `Pcg64::seed_from_u64`), two uniform variates a sample through the Box–Muller transform
//! z = √(−2 ln u₁)·cos(2π u₂) (Box & Muller, Ann. Math. Statist. 29, 1958): the same seed, the
//! same noise, bit for bit, on any machine and thread count. A study disperses the noise by
//! drawing `seed` (e.g. `stages[name=drogue].trigger.BarometricBelow.sensor.seed`).
//!
//! **Work.** Each sample costs one interpolation and one height; the number of samples is
//! bounded by validation: `sample_rate_hz · integration.max_time_s ≤ 1e8`.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::case::BaroSensor;

/// Largest number of samples a sensor may take in a run (`sample_rate_hz · max_time_s`).
pub const MAX_SENSOR_SAMPLES: f64 = 1e8;

/// What the sensor's logic waits for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Detect {
    /// The filtered reading at or below an altitude \[m\].
    Below(f64),
    /// Apogee (a reading below the previous one), then a delay \[s\].
    Apogee { delay_s: f64 },
}

/// One armed sensor: its samples so far and, once its logic is satisfied, the firing time.
#[derive(Clone, Debug)]
pub(crate) struct SensorRun {
    detect: Detect,
    t_arm: f64,
    dt: f64,
    /// The filter's gain a = 1 − exp(−Δt/τ).
    gain: f64,
    noise_m: f64,
    rng: Pcg64,
    /// Index of the next sample.
    next: u64,
    /// The filtered reading of the last sample (NaN before the first).
    filtered: f64,
    /// When the stage fires (the detecting sample's time, plus the delay after apogee).
    fire_at: Option<f64>,
}

impl SensorRun {
    /// A sensor armed at `t_arm` waiting for `detect`.
    pub(crate) fn new(sensor: &BaroSensor, detect: Detect, t_arm: f64) -> Self {
        let dt = 1.0 / sensor.sample_rate_hz;
        SensorRun {
            detect,
            t_arm,
            dt,
            gain: if sensor.lag_s > 0.0 {
                -(-dt / sensor.lag_s).exp_m1()
            } else {
                1.0
            },
            noise_m: sensor.noise_m,
            rng: Pcg64::seed_from_u64(sensor.seed),
            next: 0,
            filtered: f64::NAN,
            fire_at: None,
        }
    }

    /// A standard normal variate (Box–Muller, module docs).
    fn standard_normal(&mut self) -> f64 {
        let u1 = unit_open(self.rng.next_u64());
        let u2 = unit_open(self.rng.next_u64());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Takes every sample due at or before `t_upto`, the true altitude at a sample time from
    /// `altitude`, until the logic is satisfied.
    pub(crate) fn advance(&mut self, t_upto: f64, mut altitude: impl FnMut(f64) -> f64) {
        while self.fire_at.is_none() {
            let t = self.t_arm + self.next as f64 * self.dt;
            if t > t_upto {
                return;
            }
            let noise = if self.noise_m > 0.0 {
                self.noise_m * self.standard_normal()
            } else {
                0.0
            };
            let reading = altitude(t) + noise;
            let previous = self.filtered;
            self.filtered = if self.next == 0 {
                reading
            } else {
                previous + self.gain * (reading - previous)
            };
            self.next += 1;
            self.fire_at = match self.detect {
                Detect::Below(h) if self.filtered <= h => Some(t),
                Detect::Apogee { delay_s } if self.filtered < previous => Some(t + delay_s),
                _ => None,
            };
        }
    }

    /// When the stage fires, once known.
    pub(crate) fn fire_at(&self) -> Option<f64> {
        self.fire_at
    }

    /// The event function: t_f − t once the firing time t_f is known, +1 before.
    pub(crate) fn event_value(&self, t: f64) -> f64 {
        self.fire_at.map_or(1.0, |t_fire| t_fire - t)
    }

    /// The filtered reading of the last sample taken \[m\].
    pub(crate) fn filtered_m(&self) -> f64 {
        self.filtered
    }
}

/// A uniform variate in (0, 1) from the top 53 bits of `bits`: (k + ½)/2⁵³, never 0 or 1.
fn unit_open(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensor(noise_m: f64, lag_s: f64, sample_rate_hz: f64) -> BaroSensor {
        BaroSensor {
            noise_m,
            lag_s,
            sample_rate_hz,
            seed: 7,
        }
    }

    /// The discrete filter on a ramp settles to the closed-form delay d = Δt(1 − a)/a.
    #[test]
    fn the_lag_on_a_ramp_is_the_closed_form_delay() {
        let (tau, rate, v) = (0.5, 50.0, 20.0);
        let mut s = SensorRun::new(&sensor(0.0, tau, rate), Detect::Below(-1e9), 0.0);
        s.advance(20.0, |t| 5000.0 - v * t);
        let dt = 1.0 / rate;
        let a = 1.0 - (-dt / tau).exp();
        let d = dt * (1.0 - a) / a;
        // y at t = 20 s equals r(20 − d) once the transient e^(−t/τ) has died (e^(−40))
        let expected = 5000.0 - v * (20.0 - d);
        assert!(
            (s.filtered_m() - expected).abs() < 1e-9,
            "{} vs {expected}",
            s.filtered_m()
        );
        assert!((d - (tau - dt / 2.0)).abs() < dt * dt / tau, "d = {d}");
    }

    /// An ideal sensor fires at the first sample at or below the altitude; apogee is the first
    /// sample below the previous one.
    #[test]
    fn ideal_sensor_logic() {
        let mut s = SensorRun::new(&sensor(0.0, 0.0, 10.0), Detect::Below(900.0), 1.0);
        s.advance(100.0, |t| 1000.0 - 10.0 * (t - 1.0));
        // h = 900 at t = 11 s exactly: sample 100 (t = 1 + 100·0.1)
        let t = s.fire_at().unwrap_or(f64::NAN);
        assert!((t - 11.0).abs() < 1e-12, "{t}");
        assert_eq!(s.event_value(10.0), t - 10.0);
        let mut a = SensorRun::new(
            &sensor(0.0, 0.0, 10.0),
            Detect::Apogee { delay_s: 2.0 },
            0.0,
        );
        a.advance(10.0, |t| 100.0 - (t - 3.04) * (t - 3.04));
        // apex at 3.04 s: the first lower sample is t = 3.1 (h(3.1) < h(3.0))
        let t = a.fire_at().unwrap_or(f64::NAN);
        assert!((t - 5.1).abs() < 1e-12, "{t}");
    }

    /// The noise is reproducible from the seed and has the stated spread.
    #[test]
    fn noise_is_seeded_and_has_its_sigma() {
        let draw = |seed| {
            let mut s = SensorRun::new(
                &BaroSensor {
                    seed,
                    ..sensor(3.0, 0.0, 1000.0)
                },
                Detect::Below(-1e9),
                0.0,
            );
            (0..20_000)
                .map(|k| {
                    s.advance(k as f64 * 1e-3, |_| 0.0);
                    s.filtered_m()
                })
                .collect::<Vec<_>>()
        };
        let (a, b, c) = (draw(7), draw(7), draw(8));
        assert_eq!(a, b);
        assert_ne!(a, c);
        let n = a.len() as f64;
        let mean = a.iter().sum::<f64>() / n;
        let var = a.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        // 20 000 samples: the mean within 4 standard errors (4·3/√n = 0.085 m), σ within
        // 4 standard errors of a sample standard deviation (4·3/√(2n) = 0.060 m)
        assert!(mean.abs() < 0.085, "mean {mean}");
        assert!((var.sqrt() - 3.0).abs() < 0.060, "sigma {}", var.sqrt());
    }
}
