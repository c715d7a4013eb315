//! The landing analysis of a study: the landing points of its completed runs, their
//! dispersion ([`crate::dispersion`]), the zone probabilities ([`crate::zones`]) and the
//! landing outputs.
//!
//! A study whose runs report `landing.latitude_deg` and `landing.longitude_deg` (ParSim; a
//! simulator without a landing point, such as TumSim today or the toy, has no landing
//! analysis and none of these files) writes:
//! - `dispersion.json`: the mean landing point, the covariance in the tangent plane at it,
//!   the σ and containment ellipses with their empirical containment and Wilson intervals,
//!   CEP50/CEP95, the farthest landing, and per zone its probability, Wilson interval and the
//!   runs (all of them, in index order);
//! - `landing.geojson` (RFC 7946) and `landing.kml` (KML 2.2): [`crate::map_features`];
//! - `landing_map.svg`: [`crate::landing_map`].
//!
//! Zone probabilities are over the completed runs with a landing point: P(outside the
//! recovery zone) and, per keep-out zone, P(inside), each with its 95 % Wilson interval.

use edl_core::geodesy::Ellipsoid;
use rayon::prelude::*;
use serde_json::json;

use crate::dispersion::{DEFAULT_PROBABILITIES, Dispersion, LandingPoint, mean_degrees};
use crate::spec::StudyFile;
use crate::stats;
use crate::study_geo::{LATITUDE_METRIC, LONGITUDE_METRIC, StudyGeo};
use crate::table::{ResultTable, Row};
use crate::zones::Zones;

/// The probability of one zone.
#[derive(Clone, Debug, PartialEq)]
pub struct ZoneResult {
    /// The zone's name.
    pub name: String,
    /// The recovery zone (count = landings outside) or a keep-out zone (count = inside).
    pub recovery: bool,
    /// Landings outside the recovery zone / inside the keep-out zone.
    pub count: usize,
    /// Landings in all.
    pub n: usize,
    /// 95 % Wilson interval of count / n.
    pub wilson: (f64, f64),
    /// The runs counted, in index order.
    pub runs: Vec<usize>,
}

impl ZoneResult {
    /// count / n (0 without landings).
    pub fn probability(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.count as f64 / self.n as f64
        }
    }

    /// `P(landing outside the recovery zone "x")`.
    pub fn label(&self) -> String {
        if self.recovery {
            format!("landing outside the recovery zone \"{}\"", self.name)
        } else {
            format!("landing in the keep-out zone \"{}\"", self.name)
        }
    }
}

/// Zone membership of one table row.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RowZones {
    /// Whether the row has a landing point.
    pub landed: bool,
    /// Inside the recovery zone (false without one).
    pub in_recovery: bool,
    /// Inside some keep-out zone.
    pub in_keep_out: bool,
}

/// The landing analysis of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct LandingAnalysis {
    /// The landing points of the completed runs, in run order.
    pub points: Vec<LandingPoint>,
    /// The row position (in `table.rows`) of each point.
    pub rows: Vec<usize>,
    /// The nominal run's landing point.
    pub nominal: Option<LandingPoint>,
    /// The dispersion (None with fewer than 3 points).
    pub dispersion: Option<Dispersion>,
    /// The zone probabilities: the recovery zone first, then the keep-out zones.
    pub zones: Vec<ZoneResult>,
    /// Zone membership of every row of the table.
    pub row_zones: Vec<RowZones>,
}

fn point_of(row: Row<'_>, lat: usize, lon: usize) -> Option<LandingPoint> {
    match (row.value(lat), row.value(lon)) {
        (Some(la), Some(lo)) if row.is_ok() => Some(LandingPoint {
            run: row.index,
            latitude_deg: la,
            longitude_deg: lo,
        }),
        _ => None,
    }
}

/// The containment probabilities of a study (`landing.probabilities` or the default).
pub fn probabilities(spec: &StudyFile) -> Vec<f64> {
    spec.landing.as_ref().map_or_else(
        || DEFAULT_PROBABILITIES.to_vec(),
        |l| l.probabilities.clone(),
    )
}

impl LandingAnalysis {
    /// The analysis of `table` (None when its runs report no landing point).
    pub fn compute(table: &ResultTable, geo: &StudyGeo, probabilities: &[f64]) -> Option<Self> {
        let lat = table.metric_index(LATITUDE_METRIC)?;
        let lon = table.metric_index(LONGITUDE_METRIC)?;
        let (rows, points): (Vec<usize>, Vec<LandingPoint>) = table
            .rows()
            .enumerate()
            .filter_map(|(i, r)| point_of(r, lat, lon).map(|p| (i, p)))
            .unzip();
        let nominal = point_of(table.nominal(), lat, lon);
        let e = geo.ellipsoid;
        let (dispersion, membership) = rayon::join(
            || Dispersion::compute(&points, e, probabilities),
            || membership(&points, &geo.zones, &e),
        );
        let mut row_zones = vec![RowZones::default(); table.len()];
        for (k, &pos) in rows.iter().enumerate() {
            let (rec, keep) = &membership[k];
            row_zones[pos] = RowZones {
                landed: true,
                in_recovery: *rec,
                in_keep_out: keep.iter().any(|&b| b),
            };
        }
        let mut zones = Vec::new();
        let n = points.len();
        let result = |name: &str, recovery: bool, hit: &dyn Fn(usize) -> bool| {
            let runs: Vec<usize> = (0..n).filter(|&k| hit(k)).map(|k| points[k].run).collect();
            ZoneResult {
                name: name.to_string(),
                recovery,
                count: runs.len(),
                n,
                wilson: stats::wilson_interval(runs.len(), n),
                runs,
            }
        };
        if let Some(z) = &geo.zones.recovery {
            zones.push(result(&z.name, true, &|k| !membership[k].0));
        }
        for (j, z) in geo.zones.keep_out.iter().enumerate() {
            zones.push(result(&z.name, false, &|k| membership[k].1[j]));
        }
        Some(LandingAnalysis {
            points,
            rows,
            nominal,
            dispersion,
            zones,
            row_zones,
        })
    }

    /// The content of dispersion.json (module docs).
    pub fn to_json(&self, provenance: &crate::provenance::Provenance) -> serde_json::Value {
        let dispersion = self.dispersion.as_ref().map(|d| {
            let (lat, lon) = mean_degrees(d);
            let (se, sn, rho) = d.std_east_north();
            let ellipses: Vec<serde_json::Value> = d
                .ellipses()
                .map(|e| {
                    json!({
                        "label": e.label,
                        "k": e.k,
                        "normal_probability": e.probability,
                        "semi_major_m": e.semi_major_m,
                        "semi_minor_m": e.semi_minor_m,
                        "orientation_deg": e.orientation_deg,
                        "inside": e.inside,
                        "runs": e.n,
                        "containment": e.containment(),
                        "containment_ci95": [e.wilson.0, e.wilson.1],
                    })
                })
                .collect();
            json!({
                "runs": d.n,
                "mean": {"latitude_deg": lat, "longitude_deg": lon},
                "covariance_en_m2": d.covariance,
                "std_east_m": se,
                "std_north_m": sn,
                "correlation": rho,
                "principal_variances_m2": d.eigenvalues,
                "major_axis_azimuth_deg": d.orientation_deg,
                "ellipses": ellipses,
                "cep50_m": d.cep50_m,
                "cep95_m": d.cep95_m,
                "farthest": {"run": d.farthest.0, "distance_from_mean_m": d.farthest.1},
            })
        });
        let zones: Vec<serde_json::Value> = self
            .zones
            .iter()
            .map(|z| {
                json!({
                    "name": z.name,
                    "kind": if z.recovery { "recovery" } else { "keep_out" },
                    "event": z.label(),
                    "count": z.count,
                    "runs": z.n,
                    "probability": z.probability(),
                    "ci95": [z.wilson.0, z.wilson.1],
                    "run_indices": z.runs,
                })
            })
            .collect();
        json!({
            "provenance": provenance,
            "landing_points": self.points.len(),
            "dispersion": dispersion,
            "zones": zones,
        })
    }

    /// The lines of the printed study summary: the dispersion and each zone's probability.
    pub fn summary_lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        match &self.dispersion {
            Some(d) => out.push(d.summary_line()),
            None => out.push(format!(
                "Landing dispersion: {} landing points, too few for statistics (3 needed).",
                self.points.len()
            )),
        }
        for z in &self.zones {
            out.push(format!(
                "P({}) = {:.4} [{:.4}, {:.4}] (95 % Wilson; {} of {} landings).",
                z.label(),
                z.probability(),
                z.wilson.0,
                z.wilson.1,
                z.count,
                z.n
            ));
        }
        out
    }
}

/// (in the recovery zone, in each keep-out zone) of every point.
fn membership(points: &[LandingPoint], zones: &Zones, e: &Ellipsoid) -> Vec<(bool, Vec<bool>)> {
    points
        .par_iter()
        .with_min_len(256)
        .map(|p| {
            (
                zones.recovery.as_ref().is_some_and(|z| z.contains(p, e)),
                zones.keep_out.iter().map(|z| z.contains(p, e)).collect(),
            )
        })
        .collect()
}
