//! GeoJSON export (RFC 7946) of map features ([`crate::map_features`]), through the georust
//! `geojson` crate's types.
//!
//! One FeatureCollection: each feature with its geometry (Point, LineString with the altitude
//! as third coordinate, Polygon, or MultiPolygon for a zone of several polygons) and its
//! properties (`kind`, `name`, and the feature's own). Positions are [longitude, latitude]
//! (RFC 7946 §3.1.1: longitude first) in WGS-84 degrees (RFC 7946 §4; for a case on a sphere
//! the coordinates are the sphere's), exterior rings counter-clockwise and holes clockwise
//! (§3.1.6). The provenance is a foreign member `edl_provenance` of the collection (§6.1).
//!
//! Decision where RFC 7946 asks for splitting (§3.1.9: a geometry crossing the antimeridian
//! SHOULD be cut in two): rings and lines are written unwrapped (longitudes continuing past
//! ±180°, each edge the shorter way round), which GDAL and web maps draw as the intended
//! shape; cutting an ellipse in two would make one zone two features. No output holds a
//! non-finite number ([`crate::finite`]).

use std::io::Write;

use geojson::{Feature, Geometry, GeometryValue};

use crate::finite::WriteError;

use crate::map_features::{MapFeature, Shape};

fn geometry(shape: &Shape) -> Geometry {
    match shape {
        Shape::Point(p) => Geometry::new_point(*p),
        Shape::Track(pts) => Geometry::new_line_string(pts.iter().copied()),
        Shape::Polygons(polys) if polys.len() == 1 => {
            Geometry::new_polygon(polys[0].iter().map(|r| r.iter().copied()))
        }
        Shape::Polygons(polys) => Geometry::new(GeometryValue::new_multi_polygon(
            polys.iter().map(|p| p.iter().map(|r| r.iter().copied())),
        )),
    }
}

/// The GeoJSON text of `features` (compact, one line), with the provenance line as a foreign
/// member; Err names a non-finite value ([`write_geojson`] into memory).
pub fn to_geojson(features: Vec<MapFeature>, provenance: &str) -> Result<String, String> {
    let mut out = Vec::new();
    write_geojson(&mut out, features, provenance).map_err(|e| match e {
        WriteError::NotFinite(m) => m,
        WriteError::Io(e) => e.to_string(),
    })?;
    String::from_utf8(out).map_err(|e| e.to_string())
}

/// The geojson crate's feature of one map feature.
fn to_feature(f: MapFeature) -> Feature {
    let mut properties = f.properties;
    properties.insert("name".to_string(), serde_json::Value::from(f.name));
    Feature {
        bbox: None,
        geometry: Some(geometry(&f.shape)),
        id: None,
        properties: Some(properties),
        foreign_members: None,
    }
}

/// Writes the FeatureCollection of `features` into `out`, one feature at a time (taken from
/// the iterator, serialised, dropped), with the provenance line as the foreign member
/// `edl_provenance`: the bytes serde_json gives the whole collection
/// (`{"type":"FeatureCollection","features":[…],"edl_provenance":"…"}`). Each feature is
/// checked for a non-finite number before it is written; the error names its path in the
/// collection (`[1][k]…`: the collection is a map whose second entry holds the features).
pub fn write_geojson(
    out: &mut dyn Write,
    features: impl IntoIterator<Item = MapFeature>,
    provenance: &str,
) -> Result<(), WriteError> {
    let json = |e: serde_json::Error| WriteError::Io(e.into());
    out.write_all(br#"{"type":"FeatureCollection","features":["#)
        .map_err(WriteError::Io)?;
    for (k, f) in features.into_iter().enumerate() {
        let feature = to_feature(f);
        if let Some((path, v)) = edl_core::finite::first_non_finite(&feature) {
            return Err(WriteError::NotFinite(format!(
                "`[1][{k}]{path}` is {}: a non-finite number cannot be written to JSON",
                edl_core::limits::format_number(v)
            )));
        }
        if k > 0 {
            out.write_all(b",").map_err(WriteError::Io)?;
        }
        serde_json::to_writer(&mut *out, &feature).map_err(json)?;
    }
    out.write_all(br#"],"edl_provenance":"#)
        .map_err(WriteError::Io)?;
    serde_json::to_writer(&mut *out, provenance).map_err(json)?;
    out.write_all(b"}").map_err(WriteError::Io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map_features::Style;

    #[test]
    fn longitude_first_and_rfc7946_winding() {
        let f = MapFeature {
            folder: "x",
            name: "a point".into(),
            style: Style::LandingOk,
            shape: Shape::Point([-6.739, 37.097]),
            properties: serde_json::Map::new(),
        };
        let square = vec![vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ]];
        let g = MapFeature {
            shape: Shape::Polygons(vec![square]),
            ..f.clone()
        };
        let text = to_geojson(vec![f.clone(), g.clone()], "edl test").unwrap();
        // The streamed text is what serde_json gives the whole collection.
        let whole = geojson::FeatureCollection {
            bbox: None,
            features: vec![to_feature(f.clone()), to_feature(g.clone())],
            foreign_members: Some(geojson::JsonObject::from_iter([(
                "edl_provenance".to_string(),
                serde_json::json!("edl test"),
            )])),
        };
        assert_eq!(text, serde_json::to_string(&whole).unwrap());
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["type"], "FeatureCollection");
        assert_eq!(v["edl_provenance"], "edl test");
        let c = &v["features"][0]["geometry"]["coordinates"];
        // El Arenosillo: longitude −6.739 first, latitude 37.097 second.
        assert_eq!((c[0].as_f64(), c[1].as_f64()), (Some(-6.739), Some(37.097)));
        let ring = v["features"][1]["geometry"]["coordinates"][0]
            .as_array()
            .unwrap();
        let pts: Vec<[f64; 2]> = ring
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        assert!(
            crate::zones::ring_area(&pts) > 0.0,
            "exterior counter-clockwise"
        );
        assert_eq!(pts.first(), pts.last());
        assert_eq!(v["features"][1]["geometry"]["type"], "Polygon");
        let bad = MapFeature {
            folder: "x",
            name: "nan".into(),
            style: Style::LandingOk,
            shape: Shape::Point([f64::NAN, 0.0]),
            properties: serde_json::Map::new(),
        };
        // A non-finite number is named by its path in the collection, as a check of the
        // whole collection names it.
        let e = to_geojson(vec![f.clone(), bad.clone()], "p").unwrap_err();
        let whole = geojson::FeatureCollection {
            bbox: None,
            features: vec![to_feature(f), to_feature(bad)],
            foreign_members: None,
        };
        let (path, _) = edl_core::finite::first_non_finite(&whole).unwrap();
        assert!(e.starts_with(&format!("`{path}` is NaN")), "{e} / {path}");
    }
}
