//! Recovery and keep-out zones: their study-file form, loading and checking, and whether a
//! landing point lies in one.
//!
//! ```ron
//! landing: Some((
//!     recovery_zone: Some((name: "recovery box", shape: Circle(latitude_deg: 36.6, longitude_deg: -7.3, radius_m: 15000.0))),
//!     keep_out: [
//!         (name: "coast", shape: Polygon(coordinates: [[[-6.9, 37.0], [-6.5, 37.0], [-6.5, 37.3], [-6.9, 37.3], [-6.9, 37.0]]])),
//!         (name: "park", shape: GeoJson(path: "zones/park.geojson")),
//!     ],
//! )),
//! ```
//!
//! # Shapes
//! - `Circle(latitude_deg, longitude_deg, radius_m)`: the points whose geodesic distance from
//!   the centre (on the case's surface, [`edl_core::planet::geodesic_inverse`]) is at most the
//!   radius.
//! - `Polygon(coordinates)`: the `coordinates` of a GeoJSON Polygon (RFC 7946 §3.1.6): a list
//!   of linear rings of `[longitude, latitude]` positions (longitude first), the exterior ring
//!   first and then the holes; each ring closed (first position = last) with at least 4
//!   positions. Either winding is accepted on input (RFC 7946 §3.1.6 says parsers should not
//!   reject the other); the exports write the exterior counter-clockwise and the holes
//!   clockwise.
//! - `GeoJson(path)`: a GeoJSON file (relative to the study file) holding a Polygon or a
//!   MultiPolygon, as a geometry, a Feature or a FeatureCollection: the zone is the union of
//!   all its polygons. Read through the `geojson` crate (georust).
//!
//! # Inside a polygon
//! Written by hand (not with the `geo` crate): the edges of a GeoJSON polygon are straight
//! lines in (longitude, latitude) (RFC 7946 §3.1.1), so the test is planar in those
//! coordinates, and the one thing a planar library does not do is the antimeridian, which has
//! to be handled before any planar test; the test itself is ten lines. Each ring is unwrapped:
//! every edge goes the shorter way round (its longitude difference wrapped into (−180°, 180°]),
//! so a polygon from 179° to −179° is the 2° wide polygon across the antimeridian, not the
//! 358° one; a polygon must therefore span less than 180° of longitude (checked). The point's
//! longitude is shifted by a multiple of 360° to lie nearest the middle of the polygon's
//! longitude range. Then the even–odd rule over all rings (a horizontal ray towards +longitude
//! crosses the boundary an odd number of times): correct for concave rings and for holes (a
//! point in a hole crosses the exterior and the hole's ring). A point exactly on an edge may
//! count either way (a set of measure zero for landing points). A bounding-box test comes
//! first. Polygons over a pole are not supported (a ring around a pole is not a closed curve
//! in (longitude, latitude)): latitudes must lie in [−89.9°, 89.9°].
//!
//! # Limits (the input contract)
//! At most [`MAX_KEEP_OUT_ZONES`] keep-out zones; each zone at most [`MAX_ZONE_VERTICES`]
//! positions in all its rings; a GeoJSON file at most [`MAX_GEOJSON_BYTES`]; latitudes in
//! [−89.9, 89.9]°, longitudes in [−360, 360]°, radii in [1, 2e7] m, names of at most
//! [`MAX_ZONE_NAME`] characters and unique. Errors name the study file, line and column of the
//! zone, the field, the value and the allowed range.

use std::path::Path;

use edl_core::geodesy::{Ellipsoid, Geodetic};
use edl_core::limits::{Bounds, format_number as fnum};
use serde::{Deserialize, Serialize};

use crate::dispersion::{LandingPoint, OUTLINE_VERTICES};

/// Most keep-out zones of one study.
pub const MAX_KEEP_OUT_ZONES: usize = 32;
/// Most positions (all rings, all polygons) of one zone.
pub const MAX_ZONE_VERTICES: usize = 10_000;
/// Largest GeoJSON zone file \[bytes\].
pub const MAX_GEOJSON_BYTES: u64 = 16 << 20;
/// Longest zone name \[characters\].
pub const MAX_ZONE_NAME: usize = 100;
/// Latitudes of zone vertices and centres \[deg\].
pub const LATITUDE_BOUNDS: Bounds = Bounds::closed(-89.9, 89.9, "deg");
/// Longitudes of zone vertices and centres \[deg\].
pub const LONGITUDE_BOUNDS: Bounds = Bounds::closed(-360.0, 360.0, "deg");
/// Radii of circular zones \[m\].
pub const RADIUS_BOUNDS: Bounds = Bounds::closed(1.0, 2e7, "m");

/// A zone as written in the study file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneSpec {
    /// A name for the report and the exports.
    pub name: String,
    /// Its shape.
    pub shape: Shape,
}

/// The shape of a zone (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Shape {
    /// A geodesic circle.
    Circle {
        /// Centre latitude \[deg\].
        latitude_deg: f64,
        /// Centre longitude \[deg\].
        longitude_deg: f64,
        /// Radius \[m\].
        radius_m: f64,
    },
    /// GeoJSON Polygon coordinates: rings of [longitude, latitude], exterior first.
    Polygon {
        /// The rings.
        coordinates: Vec<Vec<Vec<f64>>>,
    },
    /// A GeoJSON file with a Polygon or MultiPolygon (geometry, Feature or FeatureCollection).
    GeoJson {
        /// The file, relative to the study file.
        path: String,
    },
}

/// One polygon, its rings unwrapped (module docs), with its bounding box.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZonePolygon {
    /// Rings of [longitude, latitude], exterior first, closed, longitudes unwrapped.
    pub rings: Vec<Vec<[f64; 2]>>,
    /// Bounding box [lon_min, lat_min, lon_max, lat_max] of the exterior.
    pub bbox: [f64; 4],
}

/// A zone ready to test points against.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ZoneGeometry {
    /// A geodesic circle.
    Circle {
        /// Centre latitude \[deg\].
        latitude_deg: f64,
        /// Centre longitude \[deg\].
        longitude_deg: f64,
        /// Radius \[m\].
        radius_m: f64,
    },
    /// The union of polygons.
    Polygons(Vec<ZonePolygon>),
}

/// A loaded zone.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Zone {
    /// Its name.
    pub name: String,
    /// Its geometry.
    pub geometry: ZoneGeometry,
}

/// The zones of a study.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Zones {
    /// The recovery zone (P(landing outside) is reported).
    pub recovery: Option<Zone>,
    /// Keep-out zones (P(landing inside) each).
    pub keep_out: Vec<Zone>,
}

/// Why a zone is not acceptable: the field (below `landing.`) and the message.
#[derive(Clone, Debug, PartialEq)]
pub struct ZoneError {
    /// The field, e.g. `keep_out[1].shape.coordinates[0][3]`.
    pub field: String,
    /// What is wrong, with the value and the allowed range.
    pub message: String,
}

fn zone_error(field: String, message: String) -> ZoneError {
    ZoneError { field, message }
}

/// An angle difference wrapped into (−180°, 180°].
fn wrap180(d: f64) -> f64 {
    let w = d - 360.0 * (d / 360.0).round();
    if w == -180.0 { 180.0 } else { w }
}

/// Signed area of a ring in (lon, lat) degrees² (shoelace): > 0 counter-clockwise.
pub fn ring_area(ring: &[[f64; 2]]) -> f64 {
    ring.windows(2)
        .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
        .sum::<f64>()
        / 2.0
}

/// Even–odd crossing test of (x, y) against one closed ring.
fn crossings(ring: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    for w in ring.windows(2) {
        let ([x1, y1], [x2, y2]) = (w[0], w[1]);
        if (y1 > y) != (y2 > y) {
            let xi = x1 + (y - y1) * (x2 - x1) / (y2 - y1);
            if x < xi {
                inside = !inside;
            }
        }
    }
    inside
}

impl ZonePolygon {
    /// Builds a polygon from GeoJSON rings (module docs), checking every position; `field`
    /// names the coordinates for errors. `vertices` counts the zone's positions so far.
    pub fn from_rings(
        rings: &[Vec<Vec<f64>>],
        field: &str,
        vertices: &mut usize,
    ) -> Result<ZonePolygon, ZoneError> {
        if rings.is_empty() {
            return Err(zone_error(
                field.to_string(),
                "a polygon needs at least its exterior ring".into(),
            ));
        }
        let mut out: Vec<Vec<[f64; 2]>> = Vec::with_capacity(rings.len());
        let mut reference: Option<f64> = None;
        for (r, ring) in rings.iter().enumerate() {
            let rf = format!("{field}[{r}]");
            *vertices = vertices.saturating_add(ring.len());
            if *vertices > MAX_ZONE_VERTICES {
                return Err(zone_error(
                    rf,
                    format!("the zone has more than {MAX_ZONE_VERTICES} positions"),
                ));
            }
            if ring.len() < 4 {
                return Err(zone_error(
                    rf,
                    format!(
                        "a linear ring needs at least 4 positions (closed: the last repeats the first), it has {}",
                        ring.len()
                    ),
                ));
            }
            let mut unwrapped: Vec<[f64; 2]> = Vec::with_capacity(ring.len());
            for (v, pos) in ring.iter().enumerate() {
                let vf = format!("{rf}[{v}]");
                if !(pos.len() == 2 || pos.len() == 3) {
                    return Err(zone_error(
                        vf,
                        format!(
                            "a position is [longitude, latitude] (or with a height), it has {} numbers",
                            pos.len()
                        ),
                    ));
                }
                let (lon, lat) = (pos[0], pos[1]);
                LONGITUDE_BOUNDS
                    .check(lon)
                    .map_err(|m| zone_error(vf.clone(), format!("longitude {} {m}", fnum(lon))))?;
                LATITUDE_BOUNDS
                    .check(lat)
                    .map_err(|m| zone_error(vf.clone(), format!("latitude {} {m}", fnum(lat))))?;
                let x = match unwrapped.last() {
                    Some(prev) => prev[0] + wrap180(lon - prev[0]),
                    None => match reference {
                        Some(r0) => r0 + wrap180(lon - r0),
                        None => lon,
                    },
                };
                unwrapped.push([x, lat]);
            }
            reference.get_or_insert(unwrapped[0][0]);
            let (first, last) = (ring[0].as_slice(), ring[ring.len() - 1].as_slice());
            if first[0] != last[0] || first[1] != last[1] {
                return Err(zone_error(
                    rf,
                    format!(
                        "the ring is not closed: it starts at [{}, {}] and ends at [{}, {}] (RFC 7946: the last position repeats the first)",
                        fnum(first[0]),
                        fnum(first[1]),
                        fnum(last[0]),
                        fnum(last[1])
                    ),
                ));
            }
            // The closing position unwraps to the first one plus a whole turn when the ring
            // winds around the pole: not a polygon in (longitude, latitude).
            let n = unwrapped.len();
            if (unwrapped[n - 1][0] - unwrapped[0][0]).abs() > 1e-9 {
                return Err(zone_error(
                    rf,
                    "the ring goes once around the Earth (around a pole): not supported".into(),
                ));
            }
            unwrapped[n - 1] = unwrapped[0];
            if ring_area(&unwrapped) == 0.0 {
                return Err(zone_error(rf, "the ring encloses no area".into()));
            }
            out.push(unwrapped);
        }
        let ext = &out[0];
        let lon_min = ext.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let lon_max = ext.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        let lat_min = ext.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let lat_max = ext.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
        if lon_max - lon_min >= 180.0 {
            return Err(zone_error(
                format!("{field}[0]"),
                format!(
                    "the polygon spans {}° of longitude (each edge taken the shorter way round): at most 180° is supported",
                    fnum(lon_max - lon_min)
                ),
            ));
        }
        // Keep the middle of the polygon within [−180°, 180°].
        let shift = 360.0 * (0.5 * (lon_min + lon_max) / 360.0).round();
        if shift != 0.0 {
            for ring in &mut out {
                for p in ring.iter_mut() {
                    p[0] -= shift;
                }
            }
        }
        Ok(ZonePolygon {
            rings: out,
            bbox: [lon_min - shift, lat_min, lon_max - shift, lat_max],
        })
    }

    /// Whether (longitude, latitude) in degrees lies inside (module docs).
    pub fn contains(&self, longitude_deg: f64, latitude_deg: f64) -> bool {
        let [x0, y0, x1, y1] = self.bbox;
        let mid = 0.5 * (x0 + x1);
        let x = mid + wrap180(longitude_deg - mid);
        if !(x >= x0 && x <= x1 && latitude_deg >= y0 && latitude_deg <= y1) {
            return false;
        }
        self.rings
            .iter()
            .filter(|r| crossings(r, x, latitude_deg))
            .count()
            % 2
            == 1
    }

    /// The rings with the RFC 7946 winding: exterior counter-clockwise, holes clockwise.
    pub fn rfc7946_rings(&self) -> Vec<Vec<[f64; 2]>> {
        self.rings
            .iter()
            .enumerate()
            .map(|(k, ring)| {
                let ccw = ring_area(ring) > 0.0;
                let mut r = ring.clone();
                if ccw != (k == 0) {
                    r.reverse();
                }
                r
            })
            .collect()
    }
}

impl Zone {
    /// Whether a landing point lies in the zone, on the surface `e` (for circles).
    pub fn contains(&self, p: &LandingPoint, e: &Ellipsoid) -> bool {
        match &self.geometry {
            ZoneGeometry::Circle {
                latitude_deg,
                longitude_deg,
                radius_m,
            } => {
                let c = Geodetic::from_degrees(*latitude_deg, *longitude_deg, 0.0);
                edl_core::planet::geodesic_inverse(e, &c, &p.geodetic()).0 <= *radius_m
            }
            ZoneGeometry::Polygons(polygons) => polygons
                .iter()
                .any(|poly| poly.contains(p.longitude_deg, p.latitude_deg)),
        }
    }

    /// The zone as polygons with RFC 7946 winding, [longitude, latitude] positions: a circle
    /// as a ring of [`OUTLINE_VERTICES`] geodesic points (counter-clockwise, closed).
    pub fn polygons(&self, e: &Ellipsoid) -> Vec<Vec<Vec<[f64; 2]>>> {
        match &self.geometry {
            ZoneGeometry::Circle {
                latitude_deg,
                longitude_deg,
                radius_m,
            } => {
                let c = Geodetic::from_degrees(*latitude_deg, *longitude_deg, 0.0);
                let mut ring: Vec<[f64; 2]> = (0..OUTLINE_VERTICES)
                    .map(|j| {
                        // Azimuths decreasing from north: east, then south... is clockwise in
                        // azimuth, which is counter-clockwise seen with east to the right.
                        let az = -std::f64::consts::TAU * j as f64 / OUTLINE_VERTICES as f64;
                        let g = edl_core::tangent_plane::geodesic_direct(e, &c, az, *radius_m);
                        [g.longitude_rad.to_degrees(), g.latitude_rad.to_degrees()]
                    })
                    .collect();
                for j in 1..ring.len() {
                    let d = ring[j][0] - ring[j - 1][0];
                    ring[j][0] -= 360.0 * (d / 360.0).round();
                }
                let first = ring[0];
                ring.push(first);
                vec![vec![ring]]
            }
            ZoneGeometry::Polygons(p) => p.iter().map(ZonePolygon::rfc7946_rings).collect(),
        }
    }

    /// Loads a zone of the study file; `field` is its field path below `landing.`, `dir` the
    /// study file's folder.
    pub fn load(spec: &ZoneSpec, field: &str, dir: &Path) -> Result<Zone, ZoneError> {
        if spec.name.is_empty() || spec.name.chars().count() > MAX_ZONE_NAME {
            return Err(zone_error(
                format!("{field}.name"),
                format!("a zone name has 1 to {MAX_ZONE_NAME} characters"),
            ));
        }
        let geometry = match &spec.shape {
            Shape::Circle {
                latitude_deg,
                longitude_deg,
                radius_m,
            } => {
                for (name, x, b) in [
                    ("latitude_deg", *latitude_deg, LATITUDE_BOUNDS),
                    ("longitude_deg", *longitude_deg, LONGITUDE_BOUNDS),
                    ("radius_m", *radius_m, RADIUS_BOUNDS),
                ] {
                    b.check(x).map_err(|m| {
                        zone_error(format!("{field}.shape.{name}"), format!("{} {m}", fnum(x)))
                    })?;
                }
                ZoneGeometry::Circle {
                    latitude_deg: *latitude_deg,
                    longitude_deg: *longitude_deg,
                    radius_m: *radius_m,
                }
            }
            Shape::Polygon { coordinates } => {
                let mut count = 0;
                ZoneGeometry::Polygons(vec![ZonePolygon::from_rings(
                    coordinates,
                    &format!("{field}.shape.coordinates"),
                    &mut count,
                )?])
            }
            Shape::GeoJson { path } => ZoneGeometry::Polygons(load_geojson(
                &dir.join(path),
                &format!("{field}.shape.path"),
            )?),
        };
        Ok(Zone {
            name: spec.name.clone(),
            geometry,
        })
    }
}

/// The polygons of a GeoJSON file (module docs).
fn load_geojson(path: &Path, field: &str) -> Result<Vec<ZonePolygon>, ZoneError> {
    let err = |m: String| zone_error(field.to_string(), format!("{}: {m}", path.display()));
    let meta = std::fs::metadata(path).map_err(|e| err(format!("cannot read it: {e}")))?;
    if !meta.is_file() {
        return Err(err("is not a file".into()));
    }
    if meta.len() > MAX_GEOJSON_BYTES {
        return Err(err(format!(
            "{} bytes: a zone file has at most {MAX_GEOJSON_BYTES} bytes",
            meta.len()
        )));
    }
    let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read it: {e}")))?;
    // serde_json gives the line and column of a syntax error; the geojson crate its meaning.
    if let Err(e) = serde_json::from_str::<serde_json::Value>(&text) {
        return Err(err(format!("{}:{}: not JSON: {e}", e.line(), e.column())));
    }
    let gj: geojson::GeoJson = text
        .parse()
        .map_err(|e: geojson::Error| err(format!("not GeoJSON: {e}")))?;
    let mut geometries: Vec<(String, geojson::Geometry)> = Vec::new();
    match gj {
        geojson::GeoJson::Geometry(g) => geometries.push(("the geometry".into(), g)),
        geojson::GeoJson::Feature(f) => {
            if let Some(g) = f.geometry {
                geometries.push(("the feature".into(), g));
            }
        }
        geojson::GeoJson::FeatureCollection(fc) => {
            for (k, f) in fc.features.into_iter().enumerate() {
                if let Some(g) = f.geometry {
                    geometries.push((format!("feature {k}"), g));
                }
            }
        }
    }
    let mut out = Vec::new();
    let mut count = 0;
    for (what, g) in geometries {
        let polygons: Vec<Vec<Vec<Vec<f64>>>> = match g.value {
            geojson::GeometryValue::Polygon { coordinates } => vec![to_vecs(&coordinates)],
            geojson::GeometryValue::MultiPolygon { coordinates } => {
                coordinates.iter().map(|p| to_vecs(p)).collect()
            }
            other => {
                return Err(err(format!(
                    "{what} is a {}: a zone file holds Polygons or MultiPolygons",
                    other.type_name()
                )));
            }
        };
        for (k, rings) in polygons.iter().enumerate() {
            let poly =
                ZonePolygon::from_rings(rings, &format!("{what}, polygon {k}, ring"), &mut count)
                    .map_err(|e| err(format!("{}: {}", e.field, e.message)))?;
            out.push(poly);
        }
    }
    if out.is_empty() {
        return Err(err("holds no polygon".into()));
    }
    Ok(out)
}

fn to_vecs(rings: &[Vec<geojson::Position>]) -> Vec<Vec<Vec<f64>>> {
    rings
        .iter()
        .map(|r| r.iter().map(|p| p.as_slice().to_vec()).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(points: &[[f64; 2]]) -> Vec<Vec<f64>> {
        points.iter().map(|p| p.to_vec()).collect()
    }

    fn polygon(rings: &[&[[f64; 2]]]) -> ZonePolygon {
        let rings: Vec<Vec<Vec<f64>>> = rings.iter().map(|r| ring(r)).collect();
        ZonePolygon::from_rings(&rings, "coordinates", &mut 0).unwrap()
    }

    #[test]
    fn square_with_a_hole() {
        // 10° × 10° square with a 4° × 4° hole in the middle (hole wound clockwise).
        let p = polygon(&[
            &[
                [0.0, 0.0],
                [10.0, 0.0],
                [10.0, 10.0],
                [0.0, 10.0],
                [0.0, 0.0],
            ],
            &[[3.0, 3.0], [3.0, 7.0], [7.0, 7.0], [7.0, 3.0], [3.0, 3.0]],
        ]);
        assert!(p.contains(1.0, 1.0));
        assert!(p.contains(9.0, 5.0));
        assert!(!p.contains(5.0, 5.0), "in the hole");
        assert!(!p.contains(11.0, 5.0));
        assert!(!p.contains(5.0, -0.5));
        assert!(p.contains(2.9, 5.0) && !p.contains(3.1, 5.0));
        // RFC 7946 winding of the export: exterior counter-clockwise, hole clockwise.
        let r = p.rfc7946_rings();
        assert!(ring_area(&r[0]) > 0.0 && ring_area(&r[1]) < 0.0);
        // Given clockwise, the exterior is reversed for the export.
        let cw = polygon(&[&[
            [0.0, 0.0],
            [0.0, 10.0],
            [10.0, 10.0],
            [10.0, 0.0],
            [0.0, 0.0],
        ]]);
        assert!(ring_area(&cw.rings[0]) < 0.0);
        assert!(ring_area(&cw.rfc7946_rings()[0]) > 0.0);
        assert!(cw.contains(5.0, 5.0));
    }

    #[test]
    fn concave_u_shape() {
        // A U: the notch (4..6 × 2..10) is outside although inside the bounding box.
        let p = polygon(&[&[
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 10.0],
            [6.0, 10.0],
            [6.0, 2.0],
            [4.0, 2.0],
            [4.0, 10.0],
            [0.0, 10.0],
            [0.0, 0.0],
        ]]);
        assert!(p.contains(2.0, 8.0) && p.contains(8.0, 8.0) && p.contains(5.0, 1.0));
        assert!(!p.contains(5.0, 5.0), "in the notch");
        assert!(!p.contains(5.0, 9.9));
    }

    #[test]
    fn across_the_antimeridian() {
        // From 179° E to 179° W (2° wide, across ±180°), written with either sign convention.
        for ext in [
            [
                [179.0, -1.0],
                [-179.0, -1.0],
                [-179.0, 1.0],
                [179.0, 1.0],
                [179.0, -1.0],
            ],
            [
                [179.0, -1.0],
                [181.0, -1.0],
                [181.0, 1.0],
                [179.0, 1.0],
                [179.0, -1.0],
            ],
        ] {
            let p = polygon(&[&ext]);
            assert!(p.contains(179.5, 0.0));
            assert!(p.contains(-179.5, 0.0));
            assert!(p.contains(180.0, 0.0) && p.contains(-180.0, 0.5));
            assert!(p.contains(180.5, 0.0), "the same point as −179.5°");
            assert!(!p.contains(0.0, 0.0), "the far side of the Earth");
            assert!(!p.contains(178.5, 0.0) && !p.contains(-178.5, 0.0));
            assert!(!p.contains(179.5, 1.5));
            assert!((p.bbox[2] - p.bbox[0] - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_polygons_are_refused_with_their_field() {
        let open = vec![ring(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])];
        let e = ZonePolygon::from_rings(&open, "c", &mut 0).unwrap_err();
        assert_eq!(e.field, "c[0]");
        assert!(e.message.contains("not closed"), "{}", e.message);
        let short = vec![ring(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])];
        assert!(
            ZonePolygon::from_rings(&short, "c", &mut 0)
                .unwrap_err()
                .message
                .contains("at least 4")
        );
        let bad_lat = vec![ring(&[[0.0, 0.0], [1.0, 95.0], [1.0, 1.0], [0.0, 0.0]])];
        let e = ZonePolygon::from_rings(&bad_lat, "c", &mut 0).unwrap_err();
        assert_eq!(e.field, "c[0][1]");
        assert!(e.message.contains("latitude 95"), "{}", e.message);
        let wide = vec![ring(&[
            [0.0, 0.0],
            [100.0, 0.0],
            [200.0, 1.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ])];
        assert!(ZonePolygon::from_rings(&wide, "c", &mut 0).is_err());
        let mut count = MAX_ZONE_VERTICES - 2;
        let square = vec![ring(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]])];
        assert!(
            ZonePolygon::from_rings(&square, "c", &mut count)
                .unwrap_err()
                .message
                .contains("more than")
        );
    }

    #[test]
    fn circle_is_geodesic() {
        let z = Zone {
            name: "c".into(),
            geometry: ZoneGeometry::Circle {
                latitude_deg: 37.0,
                longitude_deg: -7.0,
                radius_m: 10_000.0,
            },
        };
        let e = Ellipsoid::WGS84;
        let plane =
            edl_core::tangent_plane::TangentPlane::new(e, Geodetic::from_degrees(37.0, -7.0, 0.0));
        let at = |east: f64, north: f64| {
            let g = plane.geodetic(east, north);
            LandingPoint {
                run: 0,
                latitude_deg: g.latitude_rad.to_degrees(),
                longitude_deg: g.longitude_rad.to_degrees(),
            }
        };
        assert!(z.contains(&at(9_999.0, 0.0), &e));
        assert!(!z.contains(&at(0.0, 10_001.0), &e));
        assert!(z.contains(&at(-7000.0, -7000.0), &e));
        let rings = z.polygons(&e);
        assert!(ring_area(&rings[0][0]) > 0.0, "counter-clockwise");
    }
}
