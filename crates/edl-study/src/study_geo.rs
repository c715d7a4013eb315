//! The geography of a study, for its landing analysis: the surface the landing points lie on,
//! the launch site, the loaded zones, and the nominal run's trajectory with the surface wind.
//!
//! [`StudyGeo::prepare`] is what `edl check` and `edl study` both do with the `landing`
//! options (so that `check` rejects whatever `study` would): the containment probabilities
//! are checked against [`crate::spec::PROBABILITY_BOUNDS`], the zones loaded
//! ([`crate::zones::Zone::load`]), `color_by` checked against the nominal run's metrics, and a
//! zone or zone constraint refused when the nominal run reports no landing point; every error
//! names the study file, line and column, the field, the value and the allowed range.
//!
//! - Surface: the case's: WGS-84 for `earth.model: Wgs84`, the sphere of `earth.radius_m` for
//!   `Spherical` and `RotatingSphere`, the 6 371 km mapping sphere for `Flat` (ParSim); WGS-84
//!   for TumSim.
//! - Launch site: ParSim's `launch_site`, or without it the ground point `initial.range_m`
//!   back from the release along the geodesic of the reversed initial heading (ParSim's own
//!   construction, exact on the sphere; on WGS-84 ParSim uses the great circle, which differs
//!   by far less than the landing dispersion at the ranges of its cases). None for TumSim: its
//!   landing map is then about the mean landing point.
//! - Track: the nominal case run once more with its trajectory kept (the runs of a study keep
//!   only summaries), thinned to at most [`MAX_TRACK_POINTS`] rows (evenly by row, the last
//!   row kept); the surface wind is the trajectory's `wind_north_m_s`/`wind_east_m_s` at its
//!   last row (ParSim). A nominal run that fails leaves both out.
//!
//! Shards write it as `geo.json` (with a checksum in shard.json) so that [`crate::output::merge()`]
//! writes the same landing outputs as one machine: the zone files and the base case are
//! relative to a study file that the merge does not have.

use std::path::{Path, PathBuf};

use edl_core::geodesy::{Ellipsoid, Geodetic};
use serde::{Deserialize, Serialize};

use crate::error::StudyError;
use crate::spec::{Base, Constraint, MAX_PROBABILITIES, PROBABILITY_BOUNDS};
use crate::study::{Outcome, RunRecord, Study};
use crate::zones::{MAX_KEEP_OUT_ZONES, Zone, ZoneError, Zones};

/// The metric of a run's landing latitude.
pub const LATITUDE_METRIC: &str = "landing.latitude_deg";
/// The metric of a run's landing longitude.
pub const LONGITUDE_METRIC: &str = "landing.longitude_deg";
/// The metric colouring the landing map by default.
pub const DEFAULT_COLOR_METRIC: &str = "landing.speed_m_s";
/// Most rows of the nominal track in the exports.
pub const MAX_TRACK_POINTS: usize = 2000;
/// The mapping sphere of ParSim's flat planet \[m\].
const FLAT_MAP_RADIUS_M: f64 = 6_371_000.0;

/// The nominal trajectory (thinned).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Track {
    /// Time \[s\].
    pub time_s: Vec<f64>,
    /// Geodetic latitude \[deg\].
    pub latitude_deg: Vec<f64>,
    /// Longitude \[deg\].
    pub longitude_deg: Vec<f64>,
    /// Altitude above the surface \[m\].
    pub altitude_m: Vec<f64>,
}

impl Track {
    /// The track of a run's trajectory, given its columns by name (`time_s`, `latitude_deg`,
    /// `longitude_deg`, `altitude_m`; a missing column is empty): [`Track::thinned`].
    pub fn from_series(series: &dyn Fn(&str) -> Option<Vec<f64>>) -> Option<Track> {
        let s = |c: &str| series(c).unwrap_or_default();
        Track::thinned(
            &s("time_s"),
            &s("latitude_deg"),
            &s("longitude_deg"),
            &s("altitude_m"),
        )
    }

    /// A track from full series, thinned to at most [`MAX_TRACK_POINTS`] rows (module docs);
    /// None if the series are empty, of unequal lengths or not finite.
    pub fn thinned(time: &[f64], lat: &[f64], lon: &[f64], alt: &[f64]) -> Option<Track> {
        let n = time.len();
        if n == 0 || lat.len() != n || lon.len() != n || alt.len() != n {
            return None;
        }
        let step = n.div_ceil(MAX_TRACK_POINTS).max(1);
        let mut rows: Vec<usize> = (0..n).step_by(step).collect();
        if rows.last() != Some(&(n - 1)) {
            rows.push(n - 1);
        }
        let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let t = Track {
            time_s: pick(time),
            latitude_deg: pick(lat),
            longitude_deg: pick(lon),
            altitude_m: pick(alt),
        };
        [&t.time_s, &t.latitude_deg, &t.longitude_deg, &t.altitude_m]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
            .then_some(t)
    }
}

/// The geography of a study (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyGeo {
    /// The surface of the landing points.
    pub ellipsoid: Ellipsoid,
    /// The launch site [latitude, longitude] \[deg\].
    pub launch_site: Option<[f64; 2]>,
    /// The zones of `landing`.
    pub zones: Zones,
    /// The nominal run's trajectory.
    pub track: Option<Track>,
    /// The wind at the nominal run's last row [north, east] \[m/s\].
    pub surface_wind_m_s: Option<[f64; 2]>,
}

impl Default for StudyGeo {
    fn default() -> Self {
        StudyGeo {
            ellipsoid: Ellipsoid::WGS84,
            launch_site: None,
            zones: Zones::default(),
            track: None,
            surface_wind_m_s: None,
        }
    }
}

fn quoted(name: &str) -> String {
    format!("\"{name}\"")
}

fn invalid(study: &Study, field: String, needles: &[&str], message: String) -> StudyError {
    let (line, column) = crate::error::locate_path(&study.text, needles)
        .map_or((None, None), |(l, c)| (Some(l), Some(c)));
    StudyError::Invalid {
        file: study.file.clone(),
        line,
        column,
        field,
        message,
    }
}

/// The folder that relative paths of the base case are resolved against.
fn case_dir(study: &Study) -> PathBuf {
    let dir = Path::new(&study.file)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    match &study.spec.base {
        Base::File(rel) => dir.join(rel).parent().map(Path::to_path_buf).unwrap_or(dir),
        Base::ParSim(_) | Base::TumSim(_) => dir,
    }
}

/// The surface and the launch site [latitude, longitude] of a ParSim case (module docs); an
/// Earth model this edl-study does not know is an error naming it.
pub fn parsim_surface_and_site(
    case: &edl_parsim::ParSimCase,
) -> Result<(Ellipsoid, [f64; 2]), StudyError> {
    use edl_parsim::EarthModel;
    let ellipsoid = match case.earth.model {
        EarthModel::Wgs84 => Ellipsoid::WGS84,
        EarthModel::Spherical | EarthModel::RotatingSphere => {
            Ellipsoid::sphere(case.earth.radius_m)
        }
        EarthModel::Flat => Ellipsoid::sphere(FLAT_MAP_RADIUS_M),
        other => return Err(StudyError::unsupported("earth.model", &other)),
    };
    let site = match &case.launch_site {
        Some(site) => [site.latitude_deg, site.longitude_deg],
        None => {
            let release =
                Geodetic::from_degrees(case.initial.latitude_deg, case.initial.longitude_deg, 0.0);
            // `range_m` already flown: the site lies that far back along the heading.
            let (azimuth_deg, distance) = if case.initial.range_m >= 0.0 {
                (case.initial.heading_deg + 180.0, case.initial.range_m)
            } else {
                (case.initial.heading_deg, -case.initial.range_m)
            };
            let g = edl_core::tangent_plane::geodesic_direct(
                &ellipsoid,
                &release,
                azimuth_deg.to_radians(),
                distance,
            );
            [g.latitude_rad.to_degrees(), g.longitude_rad.to_degrees()]
        }
    };
    Ok((ellipsoid, site))
}

impl StudyGeo {
    /// Checks the `landing` options of a study against its nominal run and loads its zones;
    /// with `with_track` also runs the nominal case once more for its trajectory (module docs).
    pub fn prepare(
        study: &Study,
        nominal: &RunRecord,
        with_track: bool,
    ) -> Result<StudyGeo, StudyError> {
        let spec = &study.spec;
        let mut geo = StudyGeo::default();
        let study_dir = Path::new(&study.file)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let names: Option<Vec<&str>> = match &nominal.outcome {
            Outcome::Ok(metrics) => Some(metrics.iter().map(|m| m.name.as_str()).collect()),
            Outcome::Failed(_) => None,
        };
        let has_landing = names
            .as_ref()
            .map(|n| n.contains(&LATITUDE_METRIC) && n.contains(&LONGITUDE_METRIC));
        if let Some(landing) = &spec.landing {
            if landing.probabilities.is_empty() || landing.probabilities.len() > MAX_PROBABILITIES {
                return Err(invalid(
                    study,
                    "landing.probabilities".into(),
                    &["landing", "probabilities"],
                    format!(
                        "{} probabilities given: 1 to {MAX_PROBABILITIES} are allowed",
                        landing.probabilities.len()
                    ),
                ));
            }
            for (k, &p) in landing.probabilities.iter().enumerate() {
                PROBABILITY_BOUNDS.check(p).map_err(|m| {
                    invalid(
                        study,
                        format!("landing.probabilities[{k}]"),
                        &["landing", "probabilities"],
                        format!("{} {m}", edl_core::limits::format_number(p)),
                    )
                })?;
            }
            if let (Some(metric), Some(names)) = (&landing.color_by, &names) {
                if !names.contains(&metric.as_str()) {
                    let all: Vec<String> = names.iter().map(|s| s.to_string()).collect();
                    let near = crate::path::nearest(metric, &all, 5);
                    let q = quoted(metric);
                    return Err(invalid(
                        study,
                        "landing.color_by".into(),
                        &["landing", "color_by", q.as_str()],
                        format!(
                            "unknown metric `{metric}`; nearest metrics of the nominal run: {}",
                            near.join(", ")
                        ),
                    ));
                }
            }
            if landing.keep_out.len() > MAX_KEEP_OUT_ZONES {
                return Err(invalid(
                    study,
                    "landing.keep_out".into(),
                    &["landing", "keep_out"],
                    format!(
                        "{} keep-out zones: at most {MAX_KEEP_OUT_ZONES} are allowed",
                        landing.keep_out.len()
                    ),
                ));
            }
            let located = |e: ZoneError, needles: &[&str]| {
                let leaf = e
                    .field
                    .rsplit('.')
                    .next()
                    .unwrap_or_default()
                    .split('[')
                    .next()
                    .unwrap_or_default()
                    .to_string();
                let mut n: Vec<&str> = needles.to_vec();
                n.push(&leaf);
                invalid(study, format!("landing.{}", e.field), &n, e.message)
            };
            if let Some(z) = &landing.recovery_zone {
                geo.zones.recovery = Some(
                    Zone::load(z, "recovery_zone", &study_dir)
                        .map_err(|e| located(e, &["landing", "recovery_zone"]))?,
                );
            }
            for (k, z) in landing.keep_out.iter().enumerate() {
                let q = quoted(&z.name);
                let needles = ["landing", "keep_out", q.as_str()];
                if landing.keep_out[..k].iter().any(|o| o.name == z.name) {
                    return Err(invalid(
                        study,
                        format!("landing.keep_out[{k}].name"),
                        &needles,
                        format!(
                            "the name \"{}\" is used by an earlier keep-out zone",
                            z.name
                        ),
                    ));
                }
                geo.zones.keep_out.push(
                    Zone::load(z, &format!("keep_out[{k}]"), &study_dir)
                        .map_err(|e| located(e, &needles))?,
                );
            }
        }
        let missing_zone = spec
            .constraints
            .iter()
            .enumerate()
            .find_map(|(k, c)| match c {
                Constraint::InRecoveryZone if geo.zones.recovery.is_none() => {
                    Some((k, "InRecoveryZone", "a `recovery_zone`"))
                }
                Constraint::OutsideKeepOutZones if geo.zones.keep_out.is_empty() => {
                    Some((k, "OutsideKeepOutZones", "at least one `keep_out` zone"))
                }
                _ => None,
            });
        if let Some((k, name, what)) = missing_zone {
            return Err(invalid(
                study,
                format!("constraints[{k}]"),
                &["constraints", name],
                format!("`{name}` needs {what} in `landing`"),
            ));
        }
        let uses_zones = geo.zones.recovery.is_some() || !geo.zones.keep_out.is_empty();
        if uses_zones && has_landing == Some(false) {
            return Err(invalid(
                study,
                "landing".into(),
                &["landing"],
                format!(
                    "zones need the landing point (`{LATITUDE_METRIC}`, `{LONGITUDE_METRIC}`), which the nominal run of the {} simulator does not report",
                    study.simulator_name()
                ),
            ));
        }
        match study.simulator_name() {
            "parsim" => geo.parsim(study, with_track),
            "tumsim" => geo.tumsim(study, with_track),
            _ => {}
        }
        Ok(geo)
    }

    fn parsim(&mut self, study: &Study, with_track: bool) {
        let Ok(case) = edl_parsim::ParSimCase::deserialize(study.base()) else {
            return;
        };
        let Ok((ellipsoid, site)) = parsim_surface_and_site(&case) else {
            return;
        };
        self.ellipsoid = ellipsoid;
        self.launch_site = Some(site);
        if !with_track {
            return;
        }
        let Ok(out) = edl_parsim::run_in(&case, Some(&case_dir(study))) else {
            return;
        };
        self.track = Track::from_series(&|c| out.series(c));
        let s = |c: &str| out.series(c).unwrap_or_default();
        let (wn, we) = (s("wind_north_m_s"), s("wind_east_m_s"));
        if let (Some(&n), Some(&e)) = (wn.last(), we.last()) {
            if n.is_finite() && e.is_finite() {
                self.surface_wind_m_s = Some([n, e]);
            }
        }
    }

    fn tumsim(&mut self, study: &Study, with_track: bool) {
        if !with_track {
            return;
        }
        let Ok(case) = edl_tumsim::TumSimCase::deserialize(study.base()) else {
            return;
        };
        let Ok(out) = edl_tumsim::run_in(&case, Some(&case_dir(study))) else {
            return;
        };
        self.track = Track::from_series(&|c| out.series(c));
    }
}
