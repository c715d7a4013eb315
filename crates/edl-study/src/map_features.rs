//! The map features of a study or a run, one list for both exports ([`crate::geojson`],
//! [`crate::kml`]): what is drawn, where, in which folder, with which style and properties.
//!
//! Positions are [longitude, latitude] in degrees (longitude first, as GeoJSON and KML write
//! them), with the altitude in metres for the trajectory. Polygons are lists of rings with the
//! RFC 7946 winding (exterior counter-clockwise, holes clockwise), closed.
//!
//! A study's features, in this order: the landing point of every completed run that reports
//! one (at most [`MAX_EXPORTED_POINTS`], the first in run order; a note says when some are
//! left out), the nominal run's landing, the mean landing point (with CEP50/CEP95), the
//! ellipses (σ, then the requested probabilities), the zones, the launch site, the nominal
//! trajectory. A landing point's `status` is `ok`, `warning` (the run gave warnings) or
//! `violation` (an envelope check of the run failed, or a constraint of the study): the KML
//! colours the points by it.

use serde_json::{Map, Value, json};

use crate::dispersion::Dispersion;
use crate::dispersion::LandingPoint;
use crate::landing::LandingAnalysis;
use crate::study_geo::{StudyGeo, Track};
use crate::table::{ResultTable, Row};

/// Most landing points in one export.
pub const MAX_EXPORTED_POINTS: usize = 100_000;

/// A feature's geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// [lon, lat].
    Point([f64; 2]),
    /// [lon, lat, altitude] positions, altitude absolute (above the surface) \[m\].
    Track(Vec<[f64; 3]>),
    /// Polygons (each a list of closed rings).
    Polygons(Vec<Vec<Vec<[f64; 2]>>>),
}

/// How a feature is drawn (the KML style; the GeoJSON `kind` property).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A completed run that landed without warnings or violations.
    LandingOk,
    /// A run with warnings.
    LandingWarning,
    /// A run violating an envelope check or a constraint.
    LandingViolation,
    /// The nominal run's landing.
    Nominal,
    /// The mean landing point.
    Mean,
    /// A dispersion ellipse.
    Ellipse,
    /// The recovery zone.
    Recovery,
    /// A keep-out zone.
    KeepOut,
    /// The launch site.
    Site,
    /// The nominal trajectory.
    Track,
}

impl Style {
    /// Every style, in the order the KML defines them.
    pub const ALL: [Style; 10] = [
        Style::LandingOk,
        Style::LandingWarning,
        Style::LandingViolation,
        Style::Nominal,
        Style::Mean,
        Style::Ellipse,
        Style::Recovery,
        Style::KeepOut,
        Style::Site,
        Style::Track,
    ];

    /// The `kind` property and KML style id.
    pub fn id(self) -> &'static str {
        match self {
            Style::LandingOk => "landing-ok",
            Style::LandingWarning => "landing-warning",
            Style::LandingViolation => "landing-violation",
            Style::Nominal => "nominal-landing",
            Style::Mean => "mean-landing",
            Style::Ellipse => "ellipse",
            Style::Recovery => "recovery-zone",
            Style::KeepOut => "keep-out-zone",
            Style::Site => "launch-site",
            Style::Track => "nominal-trajectory",
        }
    }
}

/// One feature.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFeature {
    /// The folder (KML) it belongs to.
    pub folder: &'static str,
    /// A name (the KML placemark name).
    pub name: String,
    /// The style.
    pub style: Style,
    /// The geometry.
    pub shape: Shape,
    /// Properties (GeoJSON properties, KML ExtendedData), all finite.
    pub properties: Map<String, Value>,
}

/// Folder of the landing points.
pub const FOLDER_LANDINGS: &str = "Landing points";
/// Folder of the mean, the nominal landing and the ellipses.
pub const FOLDER_DISPERSION: &str = "Dispersion";
/// Folder of the zones.
pub const FOLDER_ZONES: &str = "Zones";
/// Folder of the launch site and the trajectory.
pub const FOLDER_FLIGHT: &str = "Nominal flight";

fn props(pairs: Vec<(&str, Value)>) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("kind".to_string(), Value::Null);
    for (k, v) in pairs {
        m.insert(k.to_string(), v);
    }
    m
}

fn feature(
    folder: &'static str,
    name: String,
    style: Style,
    shape: Shape,
    mut properties: Map<String, Value>,
) -> MapFeature {
    properties.insert("kind".to_string(), json!(style.id()));
    MapFeature {
        folder,
        name,
        style,
        shape,
        properties,
    }
}

/// The status of a landed run (module docs).
pub fn landing_style(table: &ResultTable, row: Row<'_>, violates: bool) -> Style {
    let failed_check = table
        .checks
        .iter()
        .zip(row.values())
        .any(|(c, v)| *c && v == Some(0.0));
    if failed_check || violates {
        Style::LandingViolation
    } else if row.warnings > 0 {
        Style::LandingWarning
    } else {
        Style::LandingOk
    }
}

fn status_word(s: Style) -> &'static str {
    match s {
        Style::LandingViolation => "violation",
        Style::LandingWarning => "warning",
        _ => "ok",
    }
}

/// The features of a study (module docs), made one at a time as they are taken: the landing
/// points of the first `max_points` landed runs, then the others. `violates[i]` tells whether
/// row i violates a constraint of the study. A 100 000-point export is written without its
/// features ever being held together ([`crate::geojson::write_geojson`]).
pub fn study_features<'a>(
    table: &'a ResultTable,
    landing: &'a LandingAnalysis,
    geo: &StudyGeo,
    violates: &'a [bool],
    max_points: usize,
) -> impl Iterator<Item = MapFeature> + 'a {
    let speed = table.metric_index("landing.speed_m_s");
    let points = landing
        .points
        .iter()
        .zip(&landing.rows)
        .take(max_points)
        .map(move |(p, &pos)| {
            let violation = violates.get(pos).copied().unwrap_or(false);
            landing_feature(table, table.row(pos), p, speed, violation)
        });
    points.chain(other_features(landing, geo))
}

/// The feature of landing point `p`, of the run at `row` of the table (`violates`: whether
/// the run violates a constraint of the study).
fn landing_feature(
    table: &ResultTable,
    row: Row<'_>,
    p: &LandingPoint,
    speed: Option<usize>,
    violates: bool,
) -> MapFeature {
    let style = landing_style(table, row, violates);
    let mut pr = props(vec![
        ("run", json!(p.run)),
        ("status", json!(status_word(style))),
        ("warnings", json!(row.warnings)),
    ]);
    if let Some(v) = speed.and_then(|k| row.value(k)) {
        pr.insert("landing_speed_m_s".into(), json!(v));
    }
    for (j, name) in table.parameters.iter().enumerate() {
        let x = row.inputs[j];
        let v = match table.label(j, x) {
            Some(text) => json!(text),
            None => json!(x),
        };
        pr.insert(name.clone(), v);
    }
    feature(
        FOLDER_LANDINGS,
        format!("run {}", p.run),
        style,
        Shape::Point([p.longitude_deg, p.latitude_deg]),
        pr,
    )
}

/// The features after the landing points: the nominal landing, the dispersion, the zones and
/// the flight.
fn other_features(landing: &LandingAnalysis, geo: &StudyGeo) -> Vec<MapFeature> {
    let mut out = Vec::new();
    if let Some(n) = &landing.nominal {
        out.push(feature(
            FOLDER_DISPERSION,
            "nominal landing".into(),
            Style::Nominal,
            Shape::Point([n.longitude_deg, n.latitude_deg]),
            props(vec![]),
        ));
    }
    if let Some(d) = &landing.dispersion {
        out.extend(dispersion_features(d));
    }
    for z in &landing.zones {
        let zone = if z.recovery {
            geo.zones.recovery.as_ref()
        } else {
            geo.zones.keep_out.iter().find(|k| k.name == z.name)
        };
        if let Some(zone) = zone {
            let (style, what) = if z.recovery {
                (Style::Recovery, "p_outside")
            } else {
                (Style::KeepOut, "p_inside")
            };
            out.push(feature(
                FOLDER_ZONES,
                z.name.clone(),
                style,
                Shape::Polygons(zone.polygons(&geo.ellipsoid)),
                props(vec![
                    ("name", json!(z.name)),
                    (what, json!(z.probability())),
                    ("ci95_low", json!(z.wilson.0)),
                    ("ci95_high", json!(z.wilson.1)),
                    ("runs", json!(z.count)),
                    ("of_runs", json!(z.n)),
                ]),
            ));
        }
    }
    out.extend(flight_features(geo.launch_site, geo.track.as_ref()));
    out
}

fn dispersion_features(d: &Dispersion) -> Vec<MapFeature> {
    let (lat, lon) = crate::dispersion::mean_degrees(d);
    let (se, sn, rho) = d.std_east_north();
    let mut out = vec![feature(
        FOLDER_DISPERSION,
        "mean landing point".into(),
        Style::Mean,
        Shape::Point([lon, lat]),
        props(vec![
            ("runs", json!(d.n)),
            ("std_east_m", json!(se)),
            ("std_north_m", json!(sn)),
            ("correlation", json!(rho)),
            ("cep50_m", json!(d.cep50_m)),
            ("cep95_m", json!(d.cep95_m)),
            ("farthest_run", json!(d.farthest.0)),
            ("farthest_m", json!(d.farthest.1)),
        ]),
    )];
    for e in d.ellipses() {
        let (lo, hi) = e.wilson;
        out.push(feature(
            FOLDER_DISPERSION,
            format!("{} ellipse", e.label),
            Style::Ellipse,
            Shape::Polygons(vec![vec![e.outline(&d.plane)]]),
            props(vec![
                ("label", json!(e.label)),
                ("k", json!(e.k)),
                ("normal_probability", json!(e.probability)),
                ("containment", json!(e.containment())),
                ("containment_ci95_low", json!(lo)),
                ("containment_ci95_high", json!(hi)),
                ("semi_major_m", json!(e.semi_major_m)),
                ("semi_minor_m", json!(e.semi_minor_m)),
                ("orientation_deg", json!(e.orientation_deg)),
            ]),
        ));
    }
    out
}

/// The launch site and the trajectory.
pub fn flight_features(site: Option<[f64; 2]>, track: Option<&Track>) -> Vec<MapFeature> {
    let mut out = Vec::new();
    if let Some([lat, lon]) = site {
        out.push(feature(
            FOLDER_FLIGHT,
            "launch site".into(),
            Style::Site,
            Shape::Point([lon, lat]),
            props(vec![]),
        ));
    }
    if let Some(t) = track {
        let mut pts: Vec<[f64; 3]> = t
            .longitude_deg
            .iter()
            .zip(&t.latitude_deg)
            .zip(&t.altitude_m)
            .map(|((&lon, &lat), &alt)| [lon, lat, alt])
            .collect();
        for j in 1..pts.len() {
            let d = pts[j][0] - pts[j - 1][0];
            pts[j][0] -= 360.0 * (d / 360.0).round();
        }
        if pts.len() >= 2 {
            out.push(feature(
                FOLDER_FLIGHT,
                "nominal trajectory".into(),
                Style::Track,
                Shape::Track(pts),
                props(vec![
                    ("points", json!(t.time_s.len())),
                    (
                        "duration_s",
                        json!(t.time_s.last().copied().unwrap_or(0.0) - t.time_s[0]),
                    ),
                ]),
            ));
        }
    }
    out
}

/// The features of a single run: launch site, trajectory, landing point.
pub fn run_features(
    site: Option<[f64; 2]>,
    track: &Track,
    landing_speed_m_s: Option<f64>,
) -> Vec<MapFeature> {
    let mut out = flight_features(site, Some(track));
    if let (Some(&lat), Some(&lon)) = (track.latitude_deg.last(), track.longitude_deg.last()) {
        let mut pr = props(vec![]);
        if let Some(v) = landing_speed_m_s {
            pr.insert("landing_speed_m_s".into(), json!(v));
        }
        out.push(feature(
            FOLDER_FLIGHT,
            "landing".into(),
            Style::Nominal,
            Shape::Point([lon, lat]),
            pr,
        ));
    }
    out
}
