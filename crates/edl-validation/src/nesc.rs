//! NASA NESC 6DOF atmospheric check-cases (NASA/TM-2015-218675, NESC-RP-12-00770): the
//! reference time histories, the compared quantities, their differences and the cases edl
//! flies with their gates.
//!
//! The data set (folder [`crate::data_set::NESC_VAR`]) holds one CSV per case and simulator,
//! `case_NN/Atmos_NN_sim_MM.csv`, in English units (converted here: 1 ft = [`FT`] m). edl is
//! compared with SIM 4 and SIM 5 (the tight cluster of NASA's simulators) every 0.1 s over
//! 0–30 s ([`on_grid`]: times rounded to 1 ms, SIM 5's float32 time stamps included; edl
//! writes a row every 0.1 s, so no interpolation is needed); the error of a quantity is the
//! largest difference over the common times ([`max_difference`]).
//!
//! Derived quantities, computed the same way for edl and for NASA's data ([`Sample::value`]):
//! - east position: the ECEF y coordinate of the geodetic (latitude, longitude, altitude) on
//!   WGS-84 (the start is at latitude 0, longitude 0, so y is the eastward displacement);
//! - north position: a(1 − e²)·φ, the meridian arc of the latitude with the radius of
//!   curvature at the equator (a sphere dropped on the equator stays on it by symmetry);
//! - downrange, eastward (case 9): a·λ, the arc along the equator (a = 6 378 137 m);
//! - downrange, northward (case 10): a(1 − e²)·φ (over the 0.1° flown the difference to the
//!   exact arc is far below 1 µm in a difference of two trajectories);
//! - attitude: the rotation angle between two attitudes, each built from its 3-2-1 Euler
//!   angles relative to local NED ([`difference`]).

use std::collections::BTreeMap;
use std::path::Path;

use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_core::rotation::{Euler321, quaternion_ned_from_body, rotation_angle_between};

use crate::gates::{
    NESC_BRICK_ATTITUDE_DEG, NESC_BRICK_RATE_DEG_S, NESC_CANNONBALL_M, NESC_DRAG_SPHERE_M,
    NESC_DRAGLESS_POSITION_M, within,
};
use crate::{NumericCsv, ValidationError, read_numeric_csv};

/// Feet to metres (exact).
pub const FT: f64 = 0.3048;

/// The comparison times: every 0.1 s from 0 to 30 s.
pub const GRID_POINTS: usize = 301;

/// A compared quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Geodetic altitude \[m\].
    Altitude,
    /// East position: ECEF y \[m\].
    East,
    /// Downrange along the equator, a·λ \[m\].
    DownrangeEast,
    /// Downrange along the meridian, a(1 − e²)·φ \[m\].
    DownrangeNorth,
    /// North position, a(1 − e²)·φ \[m\].
    North,
    /// Attitude: the rotation angle between two attitudes \[deg\].
    Attitude,
    /// Inertial body rate p \[deg/s\].
    P,
    /// Inertial body rate q \[deg/s\].
    Q,
    /// Inertial body rate r \[deg/s\].
    R,
    /// Geodetic latitude \[deg\].
    Latitude,
    /// Longitude \[deg\].
    Longitude,
}

impl Quantity {
    /// The quantity's name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Altitude => "altitude",
            Quantity::East => "east position",
            Quantity::DownrangeEast => "downrange (east)",
            Quantity::DownrangeNorth => "downrange (north)",
            Quantity::North => "north position",
            Quantity::Attitude => "attitude (rotation angle)",
            Quantity::P => "body rate p",
            Quantity::Q => "body rate q",
            Quantity::R => "body rate r",
            Quantity::Latitude => "latitude",
            Quantity::Longitude => "longitude",
        }
    }

    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Altitude
            | Quantity::East
            | Quantity::DownrangeEast
            | Quantity::DownrangeNorth
            | Quantity::North => "m",
            Quantity::Attitude | Quantity::Latitude | Quantity::Longitude => "deg",
            Quantity::P | Quantity::Q | Quantity::R => "deg/s",
        }
    }
}

/// How a quantity is compared in a case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gate {
    /// The quantity.
    pub quantity: Quantity,
    /// The largest difference allowed (None: shown for context, never gated).
    pub tolerance: Option<f64>,
    /// Gated against SIM 4.
    pub sim4: bool,
    /// Gated against SIM 5.
    pub sim5: bool,
}

impl Gate {
    const fn both(quantity: Quantity, tolerance: f64) -> Gate {
        Gate {
            quantity,
            tolerance: Some(tolerance),
            sim4: true,
            sim5: true,
        }
    }

    const fn sim5(quantity: Quantity, tolerance: f64) -> Gate {
        Gate {
            quantity,
            tolerance: Some(tolerance),
            sim4: false,
            sim5: true,
        }
    }

    const fn context(quantity: Quantity) -> Gate {
        Gate {
            quantity,
            tolerance: None,
            sim4: false,
            sim5: false,
        }
    }

    /// Whether the difference `error` to simulator `sim` (4 or 5) passes this gate (a NaN
    /// never does); `None` when the gate does not apply to that simulator.
    pub fn passes(&self, sim: u32, error: f64) -> Option<bool> {
        let gated = match sim {
            4 => self.sim4,
            5 => self.sim5,
            _ => false,
        };
        let tolerance = self.tolerance.filter(|_| gated)?;
        Some(within(error, tolerance))
    }
}

/// The simulator flying a check-case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simulator {
    /// edl-tumsim (6DOF).
    TumSim,
    /// edl-parsim's 3DOF point mass.
    ParSim,
}

/// One check-case flown by one simulator.
#[derive(Debug)]
pub struct Case {
    /// NASA's case number.
    pub number: u32,
    /// The simulator.
    pub simulator: Simulator,
    /// What the case is.
    pub title: &'static str,
    /// The compared quantities and their gates.
    pub gates: &'static [Gate],
}

impl Case {
    /// The case file, relative to the workspace root: `validation/cases/nesc_NN.ron` (TumSim)
    /// or `nesc_NN_parsim.ron` (ParSim).
    pub fn file(&self) -> String {
        format!("validation/cases/{}.ron", self.id())
    }

    /// The case's identifier: `nesc_NN` or `nesc_NN_parsim`.
    pub fn id(&self) -> String {
        match self.simulator {
            Simulator::TumSim => format!("nesc_{:02}", self.number),
            Simulator::ParSim => format!("nesc_{:02}_parsim", self.number),
        }
    }
}

/// Position gates of ParSim's cases 6 and 7 (issue 13): altitude, east and north position.
const PARSIM_POSITION: &[Gate] = &[
    Gate::sim5(Quantity::Altitude, NESC_DRAG_SPHERE_M),
    Gate::sim5(Quantity::East, NESC_DRAG_SPHERE_M),
    Gate::sim5(Quantity::North, NESC_DRAG_SPHERE_M),
];

/// The six cases of the data set flown by TumSim, and cases 6 and 7 flown by ParSim (a sphere
/// whose only aerodynamic force is drag along the air-relative velocity flies the same
/// trajectory whatever its attitude).
pub const CASES: [Case; 8] = [
    Case {
        number: 1,
        simulator: Simulator::TumSim,
        title: "dragless sphere",
        gates: &[
            Gate::both(Quantity::Altitude, NESC_DRAGLESS_POSITION_M),
            Gate::both(Quantity::East, NESC_DRAGLESS_POSITION_M),
        ],
    },
    Case {
        number: 2,
        simulator: Simulator::TumSim,
        title: "tumbling brick, no aerodynamics",
        gates: &[
            Gate::both(Quantity::Attitude, NESC_BRICK_ATTITUDE_DEG),
            Gate::both(Quantity::P, NESC_BRICK_RATE_DEG_S),
            Gate::both(Quantity::Q, NESC_BRICK_RATE_DEG_S),
            Gate::both(Quantity::R, NESC_BRICK_RATE_DEG_S),
            Gate::context(Quantity::Altitude),
            Gate::context(Quantity::Latitude),
            Gate::context(Quantity::Longitude),
        ],
    },
    Case {
        number: 6,
        simulator: Simulator::TumSim,
        title: "sphere with drag",
        gates: &[Gate::sim5(Quantity::Altitude, NESC_DRAG_SPHERE_M)],
    },
    Case {
        number: 7,
        simulator: Simulator::TumSim,
        title: "sphere with drag, steady wind",
        gates: &[Gate::sim5(Quantity::Altitude, NESC_DRAG_SPHERE_M)],
    },
    Case {
        number: 9,
        simulator: Simulator::TumSim,
        title: "eastward cannonball",
        gates: &[
            Gate::sim5(Quantity::Altitude, NESC_CANNONBALL_M),
            Gate::sim5(Quantity::DownrangeEast, NESC_CANNONBALL_M),
        ],
    },
    Case {
        number: 10,
        simulator: Simulator::TumSim,
        title: "northward cannonball",
        gates: &[
            Gate::sim5(Quantity::Altitude, NESC_CANNONBALL_M),
            Gate::sim5(Quantity::DownrangeNorth, NESC_CANNONBALL_M),
        ],
    },
    Case {
        number: 6,
        simulator: Simulator::ParSim,
        title: "sphere with drag",
        gates: PARSIM_POSITION,
    },
    Case {
        number: 7,
        simulator: Simulator::ParSim,
        title: "sphere with drag, steady wind",
        gates: PARSIM_POSITION,
    },
];

/// The entry of [`CASES`] for a case number and simulator.
pub fn case(number: u32, simulator: Simulator) -> Option<&'static Case> {
    CASES
        .iter()
        .find(|c| c.number == number && c.simulator == simulator)
}

/// One sample of a trajectory, SI except angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// Geodetic latitude \[deg\].
    pub lat_deg: f64,
    /// Longitude \[deg\].
    pub lon_deg: f64,
    /// Geodetic altitude \[m\].
    pub alt_m: f64,
    /// 3-2-1 Euler angles relative to local NED: yaw, pitch, roll \[deg\] (NaN for a point
    /// mass).
    pub euler_deg: [f64; 3],
    /// Inertial body rates p, q, r \[deg/s\] (NaN for a point mass).
    pub rates_deg_s: [f64; 3],
}

impl Sample {
    /// The value of `q` at this sample (0 for the attitude, which only has a difference).
    pub fn value(&self, q: Quantity) -> f64 {
        let wgs = Ellipsoid::WGS84;
        match q {
            Quantity::Altitude => self.alt_m,
            Quantity::East => {
                let g = Geodetic {
                    latitude_rad: self.lat_deg.to_radians(),
                    longitude_rad: self.lon_deg.to_radians(),
                    height_m: self.alt_m,
                };
                wgs.geodetic_to_ecef(&g)[1]
            }
            Quantity::DownrangeEast => wgs.semi_major_axis_m * self.lon_deg.to_radians(),
            Quantity::DownrangeNorth | Quantity::North => {
                let e2 = wgs.flattening * (2.0 - wgs.flattening);
                wgs.semi_major_axis_m * (1.0 - e2) * self.lat_deg.to_radians()
            }
            Quantity::P => self.rates_deg_s[0],
            Quantity::Q => self.rates_deg_s[1],
            Quantity::R => self.rates_deg_s[2],
            Quantity::Latitude => self.lat_deg,
            Quantity::Longitude => self.lon_deg,
            Quantity::Attitude => 0.0,
        }
    }

    /// The attitude's Euler angles.
    pub fn euler(&self) -> Euler321 {
        let [y, p, r] = self.euler_deg;
        Euler321 {
            yaw_rad: y.to_radians(),
            pitch_rad: p.to_radians(),
            roll_rad: r.to_radians(),
        }
    }
}

/// |a − b| for quantity `q` (the rotation angle between the two attitudes for the attitude).
pub fn difference(q: Quantity, a: &Sample, b: &Sample) -> f64 {
    match q {
        Quantity::Attitude => {
            let qa = quaternion_ned_from_body(&a.euler());
            let qb = quaternion_ned_from_body(&b.euler());
            rotation_angle_between(&qa, &qb).to_degrees()
        }
        _ => (a.value(q) - b.value(q)).abs(),
    }
}

/// Samples keyed by time in milliseconds, only on the 0.1 s grid from 0 to 30 s.
pub type Grid = BTreeMap<i64, Sample>;

/// The samples on the comparison grid: times rounded to 1 ms that are multiples of 0.1 s
/// within 0–30 s (and within 0.5 ms of it); the first sample of a time wins.
pub fn on_grid(samples: impl IntoIterator<Item = Sample>) -> Grid {
    let mut g = Grid::new();
    for s in samples {
        let ms = (s.t * 1000.0).round() as i64;
        if (0..=30_000).contains(&ms) && ms % 100 == 0 && ((ms as f64) / 1000.0 - s.t).abs() < 5e-4
        {
            g.entry(ms).or_insert(s);
        }
    }
    g
}

/// The samples of one of NASA's time histories (converted to SI).
pub fn nasa_samples(csv: &NumericCsv) -> Result<Vec<Sample>, ValidationError> {
    let t = csv.column("time")?;
    let lat = csv.column("latitude_deg")?;
    let lon = csv.column("longitude_deg")?;
    let alt = csv.column("altitudeMsl_ft")?;
    let yaw = csv.column("eulerAngle_deg_Yaw")?;
    let pitch = csv.column("eulerAngle_deg_Pitch")?;
    let roll = csv.column("eulerAngle_deg_Roll")?;
    let p = csv.column("bodyAngularRateWrtEi_deg_s_Roll")?;
    let q = csv.column("bodyAngularRateWrtEi_deg_s_Pitch")?;
    let r = csv.column("bodyAngularRateWrtEi_deg_s_Yaw")?;
    Ok((0..csv.len())
        .map(|i| Sample {
            t: t[i],
            lat_deg: lat[i],
            lon_deg: lon[i],
            alt_m: alt[i] * FT,
            euler_deg: [yaw[i], pitch[i], roll[i]],
            rates_deg_s: [p[i], q[i], r[i]],
        })
        .collect())
}

/// NASA's simulator `sim` for case `case` from the data set `dir`, on the comparison grid.
pub fn read_sim(dir: &Path, case: u32, sim: u32) -> Result<Grid, ValidationError> {
    let path = dir.join(format!("case_{case:02}/Atmos_{case:02}_sim_{sim:02}.csv"));
    Ok(on_grid(nasa_samples(&read_numeric_csv(&path)?)?))
}

/// edl's samples from its trajectory columns (`time_s`, `latitude_deg`, `longitude_deg`,
/// `altitude_m`; with `attitude`, also `yaw_deg`, `pitch_deg`, `roll_deg`, `p_deg_s`,
/// `q_deg_s`, `r_deg_s`, which a point mass lacks: NaN then). `column` returns a column by
/// name (the simulators' `series`); a missing or shorter column is an error naming it.
pub fn edl_samples(
    column: impl Fn(&str) -> Option<Vec<f64>>,
    attitude: bool,
) -> Result<Vec<Sample>, ValidationError> {
    let missing = |name: &str| ValidationError::MissingColumn {
        path: "edl trajectory".into(),
        column: name.to_string(),
    };
    let t = column("time_s").ok_or_else(|| missing("time_s"))?;
    let col = |name: &str| -> Result<Vec<f64>, ValidationError> {
        column(name)
            .filter(|c| c.len() == t.len())
            .ok_or_else(|| missing(name))
    };
    let optional = |name: &str| -> Result<Option<Vec<f64>>, ValidationError> {
        if attitude {
            col(name).map(Some)
        } else {
            Ok(None)
        }
    };
    let (lat, lon, alt) = (
        col("latitude_deg")?,
        col("longitude_deg")?,
        col("altitude_m")?,
    );
    let angles = [
        optional("yaw_deg")?,
        optional("pitch_deg")?,
        optional("roll_deg")?,
    ];
    let rates = [
        optional("p_deg_s")?,
        optional("q_deg_s")?,
        optional("r_deg_s")?,
    ];
    let at = |c: &Option<Vec<f64>>, i: usize| c.as_ref().map_or(f64::NAN, |c| c[i]);
    Ok((0..t.len())
        .map(|i| Sample {
            t: t[i],
            lat_deg: lat[i],
            lon_deg: lon[i],
            alt_m: alt[i],
            euler_deg: [0, 1, 2].map(|k| at(&angles[k], i)),
            rates_deg_s: [0, 1, 2].map(|k| at(&rates[k], i)),
        })
        .collect())
}

/// The worst difference of every gated quantity of `case` against NASA's SIM 4 and SIM 5:
/// one [`Outcome`] per gate and simulator, in the order of `case.gates`.
pub fn compare(case: &Case, edl: &Grid, sim4: &Grid, sim5: &Grid) -> Vec<Outcome> {
    let mut out = Vec::new();
    for gate in case.gates {
        for (sim, grid) in [(4, sim4), (5, sim5)] {
            let worst = max_difference(gate.quantity, edl, grid);
            out.push(Outcome {
                gate: *gate,
                sim,
                worst,
                pass: gate.passes(sim, worst.map_or(f64::INFINITY, |w| w.0)),
            });
        }
    }
    out
}

/// One gate against one of NASA's simulators.
#[derive(Clone, Copy, Debug, PartialEq)]
#[must_use]
pub struct Outcome {
    /// The gate.
    pub gate: Gate,
    /// NASA's simulator (4 or 5).
    pub sim: u32,
    /// [`max_difference`] (None: no common time).
    pub worst: Option<(f64, f64, usize)>,
    /// Whether the gate passes (None: not gated against this simulator).
    pub pass: Option<bool>,
}

impl Outcome {
    /// Why this outcome fails a test: the gate fails, or not every comparison time was
    /// compared; `None` when it passes (or is shown for context only).
    pub fn failure(&self) -> Option<String> {
        let q = self.gate.quantity;
        let (d, _, n) = self.worst.unwrap_or((f64::INFINITY, f64::NAN, 0));
        if n != GRID_POINTS {
            Some(format!("SIM {}: {n} common times", self.sim))
        } else if self.pass == Some(false) {
            Some(format!("SIM {}: {} {d} {}", self.sim, q.name(), q.unit()))
        } else {
            None
        }
    }
}

impl std::fmt::Display for Outcome {
    /// `SIM 5: altitude 1.234e-3 m (worst at 12.3 s, 301 times), within the gate`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let q = self.gate.quantity;
        let (d, t, n) = self.worst.unwrap_or((f64::INFINITY, f64::NAN, 0));
        write!(
            f,
            "SIM {}: {} {d:.3e} {} (worst at {t} s, {n} times){}",
            self.sim,
            q.name(),
            q.unit(),
            match self.pass {
                Some(true) => ", within the gate",
                Some(false) => ", OUT OF the gate",
                None => "",
            }
        )
    }
}

/// The largest difference of `q` over the times common to `a` and `b` (a NaN difference
/// counts as infinite): (difference, its time \[s\], number of common times); None if no time
/// is common.
pub fn max_difference(q: Quantity, a: &Grid, b: &Grid) -> Option<(f64, f64, usize)> {
    let mut worst: Option<(f64, f64)> = None;
    let mut n = 0;
    for (ms, sa) in a {
        if let Some(sb) = b.get(ms) {
            n += 1;
            let d = difference(q, sa, sb);
            let d = if d.is_nan() { f64::INFINITY } else { d };
            if worst.is_none_or(|(w, _)| d > w) {
                worst = Some((d, *ms as f64 / 1000.0));
            }
        }
    }
    worst.map(|(d, t)| (d, t, n))
}

/// The difference of `q` at each common time: (time \[s\], |a − b|).
pub fn difference_series(q: Quantity, a: &Grid, b: &Grid) -> Vec<(f64, f64)> {
    a.iter()
        .filter_map(|(ms, sa)| {
            b.get(ms)
                .map(|sb| (*ms as f64 / 1000.0, difference(q, sa, sb)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, lat_deg: f64, alt_m: f64) -> Sample {
        Sample {
            t,
            lat_deg,
            lon_deg: 0.0,
            alt_m,
            euler_deg: [0.0; 3],
            rates_deg_s: [0.0; 3],
        }
    }

    #[test]
    fn grid_keeps_tenths_within_30_s() {
        let g = on_grid([
            sample(0.0, 0.0, 1.0),
            sample(0.1000001, 0.0, 2.0),
            sample(0.15, 0.0, 3.0),
            sample(0.1, 0.0, 4.0),
            sample(30.1, 0.0, 5.0),
        ]);
        assert_eq!(g.keys().copied().collect::<Vec<_>>(), vec![0, 100]);
        assert_eq!(g[&100].alt_m, 2.0, "the first sample of a time wins");
    }

    #[test]
    fn differences_and_their_maximum() {
        let a = on_grid([sample(0.0, 0.0, 10.0), sample(0.1, 0.0, 10.0)]);
        let b = on_grid([
            sample(0.0, 0.0, 10.5),
            sample(0.1, 0.0, 12.0),
            sample(0.2, 0.0, 0.0),
        ]);
        assert_eq!(
            max_difference(Quantity::Altitude, &a, &b),
            Some((2.0, 0.1, 2))
        );
        // the meridian arc of 1e-5 degree of latitude: a (1 - e²) φ = 1.1057 m
        let c = on_grid([sample(0.0, 1e-5, 10.0)]);
        let north = max_difference(Quantity::North, &a, &c).map_or(0.0, |w| w.0);
        assert!((north - 1.105_74).abs() < 1e-5, "{north}");
        // a yaw of 90 degrees against 0 is a rotation of 90 degrees
        let mut turned = sample(0.0, 0.0, 10.0);
        turned.euler_deg = [90.0, 0.0, 0.0];
        let d = difference(Quantity::Attitude, &sample(0.0, 0.0, 10.0), &turned);
        assert!((d - 90.0).abs() < 1e-9, "{d}");
    }

    #[test]
    fn gates_apply_to_their_simulators() {
        let g = case(6, Simulator::TumSim).map(|c| c.gates[0]);
        assert_eq!(g.and_then(|g| g.passes(5, 4e-3)), Some(true));
        assert_eq!(g.and_then(|g| g.passes(5, 6e-3)), Some(false));
        assert_eq!(g.and_then(|g| g.passes(4, 1.0)), None);
        assert_eq!(
            case(6, Simulator::ParSim).map(Case::file).as_deref(),
            Some("validation/cases/nesc_06_parsim.ron")
        );
    }
}
