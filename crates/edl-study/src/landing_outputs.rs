//! Writing a study's landing outputs ([`crate::landing`]): `dispersion.json`,
//! `landing.geojson`, `landing.kml` and `landing_map.svg`, each with the provenance.
//!
//! Size budget, checked before anything is built: at most
//! [`crate::map_features::MAX_EXPORTED_POINTS`] landing points go into the GeoJSON and KML
//! (the first in run order; a note in summary.md gives how many were left out), at most
//! [`MAX_KML_POINTS`] into the KML (Google Earth slows down beyond that), and at most
//! [`crate::plots::LANDING_POINTS`] into the map; the estimated size of an export
//! (features × (600 bytes + 40 per dispersed parameter)) must stay below
//! [`MAX_EXPORT_BYTES`], else it is left out with a note.

use std::path::Path;

use edl_core::geodesy::Geodetic;
use edl_core::tangent_plane::TangentPlane;

use crate::error::StudyError;
use crate::landing_map::{MapEllipse, MapInput, MapZone, landing_map};
use crate::map_features::{MAX_EXPORTED_POINTS, MapFeature, study_features};
use crate::output::files::write_atomic_with;
use crate::output::{Analysis, Context, write_atomic};
use crate::study_geo::{DEFAULT_COLOR_METRIC, StudyGeo};
use crate::table::ResultTable;

/// Most landing points in landing.kml (the first in run order).
pub const MAX_KML_POINTS: usize = 10_000;

/// Largest GeoJSON or KML file of a study \[bytes\].
pub const MAX_EXPORT_BYTES: usize = 512 << 20;

/// Writes the landing outputs of a study into `dir`; returns the SVG files written (for the
/// report's list of plots) and notes of what was left out.
pub fn write(
    dir: &Path,
    ctx: &Context<'_>,
    table: &ResultTable,
    a: &Analysis,
) -> Result<(Vec<String>, Vec<String>), StudyError> {
    let Some(landing) = &a.landing else {
        return Ok((Vec::new(), Vec::new()));
    };
    let default_geo = StudyGeo::default();
    let geo = ctx.geo.unwrap_or(&default_geo);
    let line = ctx.provenance.line();
    let mut notes = Vec::new();
    let path = dir.join("dispersion.json");
    let json = crate::finite::to_string_pretty(&landing.to_json(ctx.provenance))
        .map_err(|e| StudyError::non_finite(Some(path.clone()), None, e))?;
    write_atomic(&path, json.as_bytes())?;

    let mut feasible = vec![false; table.len()];
    for &i in &a.feasible {
        feasible[i] = true;
    }
    let violates: Vec<bool> = (0..table.len())
        .map(|i| !ctx.spec.constraints.is_empty() && table.row(i).is_ok() && !feasible[i])
        .collect();
    let estimate =
        landing.points.len().min(MAX_EXPORTED_POINTS) * (600 + 40 * table.parameters.len());
    if estimate > MAX_EXPORT_BYTES {
        notes.push(format!(
            "landing.geojson and landing.kml left out: about {estimate} bytes, above the budget of {MAX_EXPORT_BYTES}"
        ));
    } else {
        let shown = landing.points.len().min(MAX_EXPORTED_POINTS);
        let kml_left_out = landing.points.len().saturating_sub(MAX_KML_POINTS);
        if kml_left_out > 0 {
            notes.push(format!(
                "landing.kml holds the first {MAX_KML_POINTS} landing points; {kml_left_out} more are in landing.geojson or runs.csv"
            ));
        }
        let left_out = landing.points.len() - shown;
        if left_out > 0 {
            notes.push(format!(
                "landing.geojson and landing.kml hold the first {MAX_EXPORTED_POINTS} landing points; {left_out} more are in runs.csv"
            ));
        }
        let title = if ctx.spec.name.is_empty() {
            "edl study: landing dispersion".to_string()
        } else {
            format!("{}: landing dispersion", ctx.spec.name)
        };
        // The two exports and the map are independent: built in parallel (three tasks, so
        // that neither export waits for the other; each writes its file). The GeoJSON is streamed into its file
        // feature by feature; the KML (Google Earth is slow beyond some 10 000 placemarks: the
        // first MAX_KML_POINTS landing points, then the other features) is built in memory.
        let geojson_path = dir.join("landing.geojson");
        let kml_path = dir.join("landing.kml");
        let (geojson, (kml, map)) = rayon::join(
            || {
                write_atomic_with(&geojson_path, &mut |w| {
                    let features = study_features(table, landing, geo, &violates, shown);
                    crate::geojson::write_geojson(w, features, &line)
                        .map_err(|e| e.at(&geojson_path))
                })
            },
            || {
                rayon::join(
                    || {
                        let kml_features: Vec<MapFeature> = study_features(
                            table,
                            landing,
                            geo,
                            &violates,
                            MAX_KML_POINTS.min(shown),
                        )
                        .collect();
                        let refs: Vec<&MapFeature> = kml_features.iter().collect();
                        let kml = crate::kml::to_kml(&refs, &title, &line)
                            .map_err(|e| StudyError::non_finite(Some(kml_path.clone()), None, e))?;
                        write_atomic(&kml_path, kml.as_bytes())
                    },
                    || map_input(ctx, table, a, geo).and_then(|m| landing_map(&m)),
                )
            },
        );
        geojson?;
        kml?;
        return finish(dir, &line, map, notes);
    }
    let map = map_input(ctx, table, a, geo).and_then(|m| landing_map(&m));
    finish(dir, &line, map, notes)
}

/// Writes the map (or notes why it is left out); returns the SVG files and the notes.
fn finish(
    dir: &Path,
    line: &str,
    map: Result<String, String>,
    mut notes: Vec<String>,
) -> Result<(Vec<String>, Vec<String>), StudyError> {
    let mut svgs = Vec::new();
    match map {
        Ok(svg) => {
            write_atomic(
                &dir.join("landing_map.svg"),
                crate::plots::stamp(svg, line).as_bytes(),
            )?;
            svgs.push("landing_map.svg".to_string());
        }
        Err(e) => notes.push(format!("landing_map.svg left out: {e}")),
    }
    Ok((svgs, notes))
}

fn map_input(
    ctx: &Context<'_>,
    table: &ResultTable,
    a: &Analysis,
    geo: &StudyGeo,
) -> Result<MapInput, String> {
    let landing = a.landing.as_ref().ok_or("no landing points")?;
    let mean = landing.dispersion.as_ref().map(|d| d.plane.origin);
    let origin = match (geo.launch_site, mean, &landing.points.first()) {
        (Some([lat, lon]), _, _) => Geodetic::from_degrees(lat, lon, 0.0),
        (None, Some(m), _) => m,
        (None, None, Some(p)) => p.geodetic(),
        (None, None, None) => return Err("no landing points".into()),
    };
    let plane = TangentPlane::new(geo.ellipsoid, origin);
    let to_plane = |lon: f64, lat: f64| plane.east_north(&Geodetic::from_degrees(lat, lon, 0.0));
    let color_metric = ctx
        .spec
        .landing
        .as_ref()
        .and_then(|l| l.color_by.clone())
        .unwrap_or_else(|| DEFAULT_COLOR_METRIC.to_string());
    let ck = table.metric_index(&color_metric);
    let points = landing
        .points
        .iter()
        .zip(&landing.rows)
        .take(crate::plots::LANDING_POINTS)
        .map(|(p, &pos)| {
            let (e, n) = to_plane(p.longitude_deg, p.latitude_deg);
            let v = ck.and_then(|k| table.row(pos).value(k)).unwrap_or(0.0);
            (e, n, v)
        })
        .collect();
    let ellipses = landing
        .dispersion
        .as_ref()
        .map(|d| {
            let sigma = d.sigma_ellipses.len();
            d.ellipses()
                .enumerate()
                .map(|(k, e)| {
                    let ring = e
                        .outline(&d.plane)
                        .iter()
                        .map(|q| to_plane(q[0], q[1]))
                        .collect();
                    let label = if k < sigma {
                        format!("{} ({:.1} %)", e.label, 100.0 * e.probability)
                    } else {
                        e.label.clone()
                    };
                    MapEllipse {
                        label,
                        sigma: k < sigma,
                        outline: ring,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    let mut zones = Vec::new();
    for (z, recovery) in geo
        .zones
        .recovery
        .iter()
        .map(|z| (z, true))
        .chain(geo.zones.keep_out.iter().map(|z| (z, false)))
    {
        let rings = z
            .polygons(&geo.ellipsoid)
            .into_iter()
            .flatten()
            .map(|r| r.iter().map(|q| to_plane(q[0], q[1])).collect())
            .collect();
        zones.push(MapZone {
            name: z.name.clone(),
            recovery,
            rings,
        });
    }
    Ok(MapInput {
        title: if ctx.spec.name.is_empty() {
            "Landing map".to_string()
        } else {
            format!("Landing map: {}", ctx.spec.name)
        },
        origin_is_site: geo.launch_site.is_some(),
        points,
        color_metric: if ck.is_some() {
            color_metric
        } else {
            "(no colour metric)".into()
        },
        ellipses,
        zones,
        nominal: landing
            .nominal
            .map(|p| to_plane(p.longitude_deg, p.latitude_deg)),
        mean: mean.map(|m| plane.east_north(&m)),
        track: geo
            .track
            .as_ref()
            .map(|t| {
                t.longitude_deg
                    .iter()
                    .zip(&t.latitude_deg)
                    .map(|(&lon, &lat)| to_plane(lon, lat))
                    .collect()
            })
            .unwrap_or_default(),
        wind: geo.surface_wind_m_s.map(|[n, e]| (n, e)),
    })
}
