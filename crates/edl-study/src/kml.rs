//! KML 2.2 export (OGC 07-147r2) of map features ([`crate::map_features`]), for Google Earth.
//!
//! A `<kml xmlns="http://www.opengis.net/kml/2.2">` with one `<Document>`: a `<Style>` per
//! [`Style`] (landing points as coloured dots by status: ok green, warning orange, violation
//! red; the nominal landing white, the mean landing point blue; ellipses as outlined polygons
//! without fill; the recovery zone green and keep-out zones red, outlined with a translucent
//! fill; the nominal trajectory a yellow line), then one `<Folder>` per feature folder, each
//! feature a `<Placemark>` with `<name>`, `<styleUrl>`, `<ExtendedData>` (its properties as
//! `<Data name=..><value>..</value></Data>`) and its geometry: `<Point>`, `<Polygon>` (a
//! `<MultiGeometry>` of them for a zone of several polygons) or, for the trajectory, a
//! `<LineString>` with `<altitudeMode>absolute</altitudeMode>` and the altitude as third
//! coordinate. Coordinates are `longitude,latitude[,altitude]` (KML's order), written with
//! Rust's shortest round-trip formatting (exact). Colours are KML's `aabbggrr`.
//!
//! Written by hand rather than with the georust `kml` crate: its writer (0.15) puts
//! `<styleUrl>` after a Placemark's geometry, against the element order of the KML 2.2 schema
//! (the Feature's `styleUrl` precedes the Placemark's geometry), and holds attributes in
//! hash maps (no fixed order, so no byte-identical outputs). The text is escaped for XML
//! (`& < > " '`).

use std::fmt::Write as _;

use crate::map_features::{MapFeature, Shape, Style};

/// Text escaped for XML content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    escape_into(&mut out, s);
    out
}

/// [`escape`], appended to `out` (most texts need no escaping and are copied as they are).
pub fn escape_into(out: &mut String, s: &str) {
    if !s
        .bytes()
        .any(|b| matches!(b, b'&' | b'<' | b'>' | b'"' | b'\'') || b < 0x20)
    {
        out.push_str(s);
        return;
    }
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Characters XML 1.0 does not allow at all.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
}

/// (line colour, line width, fill colour or None, icon colour or None, icon scale) of a style.
fn look(
    s: Style,
) -> (
    &'static str,
    f64,
    Option<&'static str>,
    Option<&'static str>,
    f64,
) {
    match s {
        Style::LandingOk => ("ff00b000", 1.0, None, Some("ff00b000"), 0.5),
        Style::LandingWarning => ("ff0090ff", 1.0, None, Some("ff0090ff"), 0.6),
        Style::LandingViolation => ("ff0000ff", 1.0, None, Some("ff0000ff"), 0.7),
        Style::Nominal => ("ffffffff", 1.0, None, Some("ffffffff"), 1.0),
        Style::Mean => ("ffff7f1f", 1.0, None, Some("ffff7f1f"), 1.0),
        Style::Ellipse => ("ffff7f1f", 2.0, None, None, 1.0),
        Style::Recovery => ("ff00b000", 2.5, Some("4000b000"), None, 1.0),
        Style::KeepOut => ("ff0000ff", 2.5, Some("400000ff"), None, 1.0),
        Style::Site => ("ff00ffff", 1.0, None, Some("ff00ffff"), 1.2),
        Style::Track => ("ff00ffff", 2.5, None, None, 1.0),
    }
}

const DOT: &str = "https://maps.google.com/mapfiles/kml/shapes/shaded_dot.png";

fn style_xml(s: &mut String, style: Style) {
    let (line, width, fill, icon, scale) = look(style);
    let _ = write!(s, "<Style id=\"{}\">", style.id());
    if let Some(c) = icon {
        let _ = write!(
            s,
            "<IconStyle><color>{c}</color><scale>{scale}</scale><Icon><href>{DOT}</href></Icon></IconStyle>"
        );
    }
    let _ = write!(
        s,
        "<LineStyle><color>{line}</color><width>{width}</width></LineStyle>"
    );
    match fill {
        Some(c) => {
            let _ = write!(
                s,
                "<PolyStyle><color>{c}</color><fill>1</fill><outline>1</outline></PolyStyle>"
            );
        }
        None => s.push_str("<PolyStyle><fill>0</fill><outline>1</outline></PolyStyle>"),
    }
    s.push_str("</Style>\n");
}

fn ring_xml(s: &mut String, tag: &str, ring: &[[f64; 2]]) {
    let _ = write!(s, "<{tag}><LinearRing><coordinates>");
    for (k, p) in ring.iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", p[0], p[1]);
    }
    let _ = write!(s, "</coordinates></LinearRing></{tag}>");
}

fn geometry_xml(s: &mut String, shape: &Shape) {
    match shape {
        Shape::Point(p) => {
            let _ = write!(
                s,
                "<Point><coordinates>{},{}</coordinates></Point>",
                p[0], p[1]
            );
        }
        Shape::Track(pts) => {
            s.push_str("<LineString><altitudeMode>absolute</altitudeMode><coordinates>");
            for (k, p) in pts.iter().enumerate() {
                if k > 0 {
                    s.push(' ');
                }
                let _ = write!(s, "{},{},{}", p[0], p[1], p[2]);
            }
            s.push_str("</coordinates></LineString>");
        }
        Shape::Polygons(polys) => {
            let multi = polys.len() > 1;
            if multi {
                s.push_str("<MultiGeometry>");
            }
            for rings in polys {
                s.push_str("<Polygon><tessellate>1</tessellate>");
                for (k, ring) in rings.iter().enumerate() {
                    let tag = if k == 0 {
                        "outerBoundaryIs"
                    } else {
                        "innerBoundaryIs"
                    };
                    ring_xml(s, tag, ring);
                }
                s.push_str("</Polygon>");
            }
            if multi {
                s.push_str("</MultiGeometry>");
            }
        }
    }
}

/// The KML text of `features` titled `title`, with the provenance line as an XML comment.
/// Err names a non-finite coordinate (none is ever written).
pub fn to_kml(features: &[&MapFeature], title: &str, provenance: &str) -> Result<String, String> {
    for f in features {
        let finite = match &f.shape {
            Shape::Point(p) => p.iter().all(|x| x.is_finite()),
            Shape::Track(pts) => pts.iter().flatten().all(|x| x.is_finite()),
            Shape::Polygons(p) => p
                .iter()
                .flatten()
                .flatten()
                .flatten()
                .all(|x| x.is_finite()),
        };
        if !finite {
            return Err(format!(
                "the feature `{}` has a non-finite coordinate",
                f.name
            ));
        }
    }
    let mut s = String::with_capacity(300 * features.len() + 4096);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(s, "<!-- {} -->", escape(&provenance.replace("--", "- -")));
    s.push_str("<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n");
    let _ = writeln!(s, "<name>{}</name>", escape(title));
    for style in Style::ALL {
        style_xml(&mut s, style);
    }
    let mut folders: Vec<&str> = Vec::new();
    for f in features {
        if !folders.contains(&f.folder) {
            folders.push(f.folder);
        }
    }
    for folder in folders {
        let _ = writeln!(s, "<Folder><name>{}</name>", escape(folder));
        for f in features.iter().filter(|f| f.folder == folder) {
            s.push_str("<Placemark><name>");
            escape_into(&mut s, &f.name);
            let _ = write!(
                s,
                "</name><styleUrl>#{}</styleUrl><ExtendedData>",
                f.style.id()
            );
            for (k, v) in &f.properties {
                s.push_str("<Data name=\"");
                escape_into(&mut s, k);
                s.push_str("\"><value>");
                match v {
                    serde_json::Value::String(t) => escape_into(&mut s, t),
                    other => escape_into(&mut s, &other.to_string()),
                }
                s.push_str("</value></Data>");
            }
            s.push_str("</ExtendedData>");
            geometry_xml(&mut s, &f.shape);
            s.push_str("</Placemark>\n");
        }
        s.push_str("</Folder>\n");
    }
    s.push_str("</Document>\n</kml>\n");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placemark_order_coordinates_and_escaping() {
        let f = MapFeature {
            folder: "Sites & points",
            name: "<launch>".into(),
            style: Style::Site,
            shape: Shape::Point([-6.739, 37.097]),
            properties: serde_json::Map::from_iter([(
                "kind".to_string(),
                serde_json::json!("launch-site"),
            )]),
        };
        let t = MapFeature {
            folder: "Sites & points",
            name: "track".into(),
            style: Style::Track,
            shape: Shape::Track(vec![[-7.0, 36.8, 100000.0], [-7.1, 36.7, 0.0]]),
            properties: serde_json::Map::new(),
        };
        let k = to_kml(&[&f, &t], "t", "edl -- x").unwrap();
        assert!(k.contains("<Folder><name>Sites &amp; points</name>"));
        assert!(k.contains(
            "<name>&lt;launch&gt;</name><styleUrl>#launch-site</styleUrl><ExtendedData>"
        ));
        // Longitude first, as KML writes coordinates.
        assert!(k.contains("<coordinates>-6.739,37.097</coordinates>"));
        assert!(k.contains("<altitudeMode>absolute</altitudeMode><coordinates>-7,36.8,100000 -7.1,36.7,0</coordinates>"));
        assert!(k.contains("<!-- edl - - x -->"));
        // styleUrl precedes the geometry in every placemark (KML 2.2 schema order).
        for p in k.split("<Placemark>").skip(1) {
            let style = p.find("<styleUrl>").unwrap();
            let geom = p
                .find("<Point>")
                .or_else(|| p.find("<LineString>"))
                .unwrap();
            assert!(style < geom);
        }
    }
}
