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

use geojson::{Feature, FeatureCollection, Geometry, GeometryValue, JsonObject};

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
/// member; Err names a non-finite value (checked on the collection before it is written).
pub fn to_geojson(features: Vec<MapFeature>, provenance: &str) -> Result<String, String> {
    let features: Vec<Feature> = features
        .into_iter()
        .map(|f| {
            let mut properties = f.properties;
            properties.insert("name".to_string(), serde_json::Value::from(f.name));
            Feature {
                bbox: None,
                geometry: Some(geometry(&f.shape)),
                id: None,
                properties: Some(properties),
                foreign_members: None,
            }
        })
        .collect();
    let mut members = JsonObject::new();
    members.insert("edl_provenance".to_string(), serde_json::json!(provenance));
    let fc = FeatureCollection {
        bbox: None,
        features,
        foreign_members: Some(members),
    };
    if let Some((path, v)) = edl_core::finite::first_non_finite(&fc) {
        return Err(format!(
            "`{path}` is {}: a non-finite number cannot be written to JSON",
            edl_core::limits::format_number(v)
        ));
    }
    serde_json::to_string(&fc).map_err(|e| e.to_string())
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
        let text = to_geojson(vec![f, g], "edl test").unwrap();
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
        assert!(to_geojson(vec![bad], "p").is_err());
    }
}
