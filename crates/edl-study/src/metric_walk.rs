//! A run's metrics straight from its typed summary: the `(name, value, is_check)` calls of
//! [`crate::metrics::visit`] on the summary's JSON value, without building that value.
//!
//! A study reduces each of its runs to the table's columns ([`crate::columns::Schema`]).
//! Through a JSON value that cost a `serde_json::Value` per run (a `String` per key, a map per
//! object, all dropped again): about 6 % of a 10 000-run ParSim Monte Carlo. This walker is a
//! serde serializer that produces nothing but those calls, with the naming of
//! [`crate::metrics`] (fields joined by `.`, an array element by its string field `name` in
//! brackets or else by its index, booleans as checks, strings and nulls skipped, an enum
//! variant as the object `{variant: …}` serde_json makes of it). The one difference is the
//! order: fields come in declaration order, where the JSON value sorts each object's keys;
//! a table places metrics by name, so the order does not reach any output (tested against
//! the JSON path on every simulator's summary).
//!
//! Written by hand: serde_json has no visitor over a value's serialization, and the naming
//! (an element named by one of its own fields, seen before its other fields) is edl's. It is
//! a serializer like [`edl_core::finite::first_non_finite`]'s walker, which it does not reuse:
//! that one names elements by index and stops at the first non-finite number, this one names
//! them by label, reports booleans and must mirror serde_json's value for every serde form.

use std::fmt;

use serde::Serialize;
use serde::ser::{self, Impossible};

/// Calls `f(name, value, is_check)` for each metric of `summary` (module docs) and returns
/// the number of elements of its top-level `warnings` array (0 without one). An error of the
/// summary's own serialization is returned as its message.
pub fn visit_serialize<T: Serialize + ?Sized>(
    summary: &T,
    f: &mut dyn FnMut(&str, f64, bool),
) -> Result<usize, String> {
    let mut walker = Walker {
        name: String::new(),
        f,
        warnings: 0,
    };
    summary
        .serialize(&mut walker)
        .map_err(|Failed(message)| message)?;
    Ok(walker.warnings)
}

/// The walk's only error: the summary's serialization failed (never for edl's summaries).
#[derive(Debug)]
struct Failed(String);

impl fmt::Display for Failed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Failed {}

impl ser::Error for Failed {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        Failed(msg.to_string())
    }
}

struct Walker<'f> {
    /// The current metric name.
    name: String,
    f: &'f mut dyn FnMut(&str, f64, bool),
    warnings: usize,
}

impl Walker<'_> {
    fn number(&mut self, v: f64) -> Result<(), Failed> {
        if v.is_finite() {
            (self.f)(&self.name, v, false);
        }
        Ok(())
    }

    /// Appends an object key to the name (with `.` unless at the top); returns the old length.
    fn push_key(&mut self, key: &str) -> usize {
        let len = self.name.len();
        if !self.name.is_empty() {
            self.name.push('.');
        }
        self.name.push_str(key);
        len
    }

    /// `value` under the object key `key`.
    fn keyed<T: Serialize + ?Sized>(&mut self, key: &str, value: &T) -> Result<(), Failed> {
        let len = self.push_key(key);
        value.serialize(&mut *self)?;
        self.name.truncate(len);
        Ok(())
    }
}

/// An array's elements, an object's fields or entries.
struct Compound<'w, 'f> {
    walker: &'w mut Walker<'f>,
    index: usize,
    /// Counting the elements of the top-level `warnings`.
    warnings: bool,
    /// The name length to restore at the end (an enum variant's key), if any.
    restore: Option<usize>,
    /// A map's key waiting for its value.
    key: Option<String>,
}

impl<'w, 'f> Compound<'w, 'f> {
    fn new(walker: &'w mut Walker<'f>, restore: Option<usize>) -> Self {
        let warnings = walker.name == "warnings";
        Compound {
            walker,
            index: 0,
            warnings,
            restore,
            key: None,
        }
    }

    /// An array element: named `[label]` by its string field `name`, else `[index]`.
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
        let len = self.walker.name.len();
        match value.serialize(Probe::Element) {
            Ok(Some(label)) => {
                self.walker.name.push('[');
                self.walker.name.push_str(&label);
                self.walker.name.push(']');
            }
            _ => {
                use fmt::Write;
                let _ = write!(self.walker.name, "[{}]", self.index);
            }
        }
        value.serialize(&mut *self.walker)?;
        self.walker.name.truncate(len);
        self.index += 1;
        if self.warnings {
            self.walker.warnings += 1;
        }
        Ok(())
    }

    fn end(self) -> Result<(), Failed> {
        if let Some(len) = self.restore {
            self.walker.name.truncate(len);
        }
        Ok(())
    }
}

macro_rules! numbers {
    ($($name:ident: $ty:ty),*) => {
        $(fn $name(self, v: $ty) -> Result<(), Failed> {
            // as serde_json's `Number::as_f64`
            self.number(v as f64)
        })*
    };
}

impl<'w, 'f> ser::Serializer for &'w mut Walker<'f> {
    type Ok = ();
    type Error = Failed;
    type SerializeSeq = Compound<'w, 'f>;
    type SerializeTuple = Compound<'w, 'f>;
    type SerializeTupleStruct = Compound<'w, 'f>;
    type SerializeTupleVariant = Compound<'w, 'f>;
    type SerializeMap = Compound<'w, 'f>;
    type SerializeStruct = Compound<'w, 'f>;
    type SerializeStructVariant = Compound<'w, 'f>;

    numbers!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64);

    fn serialize_bool(self, v: bool) -> Result<(), Failed> {
        (self.f)(&self.name, f64::from(u8::from(v)), true);
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), Failed> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Failed> {
        self.number(v)
    }
    fn serialize_char(self, _v: char) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_str(self, _v: &str) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), Failed> {
        // serde_json writes bytes as an array of numbers
        let mut seq = Compound::new(self, None);
        for b in v {
            seq.element(b)?;
        }
        seq.end()
    }
    fn serialize_none(self) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Failed> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_unit_struct(self, _n: &'static str) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
    ) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        value: &T,
    ) -> Result<(), Failed> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Failed> {
        self.keyed(variant, value)
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Compound<'w, 'f>, Failed> {
        Ok(Compound::new(self, None))
    }
    fn serialize_tuple(self, _len: usize) -> Result<Compound<'w, 'f>, Failed> {
        Ok(Compound::new(self, None))
    }
    fn serialize_tuple_struct(
        self,
        _n: &'static str,
        _len: usize,
    ) -> Result<Compound<'w, 'f>, Failed> {
        Ok(Compound::new(self, None))
    }
    fn serialize_tuple_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'w, 'f>, Failed> {
        let len = self.push_key(variant);
        Ok(Compound::new(self, Some(len)))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Compound<'w, 'f>, Failed> {
        Ok(Compound::new(self, None))
    }
    fn serialize_struct(self, _n: &'static str, _len: usize) -> Result<Compound<'w, 'f>, Failed> {
        Ok(Compound::new(self, None))
    }
    fn serialize_struct_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'w, 'f>, Failed> {
        let len = self.push_key(variant);
        Ok(Compound::new(self, Some(len)))
    }
}

/// The walk's array-like compounds: each element named by [`Compound::element`].
macro_rules! elements {
    ($($tr:ident: $method:ident),*) => {
        $(impl ser::$tr for Compound<'_, '_> {
            type Ok = ();
            type Error = Failed;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
                self.element(value)
            }
            fn end(self) -> Result<(), Failed> {
                Compound::end(self)
            }
        })*
    };
}

elements!(SerializeSeq: serialize_element, SerializeTuple: serialize_element,
    SerializeTupleStruct: serialize_field, SerializeTupleVariant: serialize_field);

/// The walk's object-like compounds: each field under its key.
macro_rules! fields {
    ($($tr:ident),*) => {
        $(impl ser::$tr for Compound<'_, '_> {
            type Ok = ();
            type Error = Failed;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Failed> {
                self.walker.keyed(key, value)
            }
            fn end(self) -> Result<(), Failed> {
                Compound::end(self)
            }
        })*
    };
}

fields!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_, '_> {
    type Ok = ();
    type Error = Failed;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Failed> {
        self.key = Some(key.serialize(KeyText)?);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
        let key = self.key.take().unwrap_or_default();
        self.walker.keyed(&key, value)
    }
    fn end(self) -> Result<(), Failed> {
        Compound::end(self)
    }
}

/// A map key as the text serde_json makes of it (strings, characters, integers, booleans).
struct KeyText;

macro_rules! key_numbers {
    ($($name:ident: $ty:ty),*) => {
        $(fn $name(self, v: $ty) -> Result<String, Failed> { Ok(v.to_string()) })*
    };
}

macro_rules! refuse {
    ($($name:ident($($arg:ty),*)),*) => {
        $(fn $name(self, $(_: $arg),*) -> Result<String, Failed> {
            Err(Failed("a map key that is not a string".to_string()))
        })*
    };
}

impl ser::Serializer for KeyText {
    type Ok = String;
    type Error = Failed;
    type SerializeSeq = Impossible<String, Failed>;
    type SerializeTuple = Impossible<String, Failed>;
    type SerializeTupleStruct = Impossible<String, Failed>;
    type SerializeTupleVariant = Impossible<String, Failed>;
    type SerializeMap = Impossible<String, Failed>;
    type SerializeStruct = Impossible<String, Failed>;
    type SerializeStructVariant = Impossible<String, Failed>;

    key_numbers!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
        serialize_bool: bool, serialize_char: char);
    refuse!(
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str)
    );

    fn serialize_str(self, v: &str) -> Result<String, Failed> {
        Ok(v.to_string())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<String, Failed> {
        value.serialize(self)
    }
    fn serialize_unit_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
    ) -> Result<String, Failed> {
        Ok(variant.to_string())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        value: &T,
    ) -> Result<String, Failed> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _value: &T,
    ) -> Result<String, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Self::SerializeSeq, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_tuple(self, _len: usize) -> Result<Self::SerializeTuple, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_tuple_struct(
        self,
        _n: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleStruct, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_tuple_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleVariant, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_struct(
        self,
        _n: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStruct, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
    fn serialize_struct_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStructVariant, Failed> {
        Err(Failed("a map key that is not a string".to_string()))
    }
}

/// An array element's label, looked for at two levels: [`Probe::Element`], the element, whose
/// string field `name` is the label when it is an object (a struct or a map) that has one;
/// [`Probe::Name`], that field's value, the label when it is a string (through `Option` and
/// newtypes). Anything else has no label (the element is then named by its index); only the
/// element's fields are looked at, not serialized.
#[derive(Clone, Copy, PartialEq)]
enum Probe {
    Element,
    Name,
}

macro_rules! no_label {
    ($($name:ident($($arg:ty),*)),*) => {
        $(fn $name(self, $(_: $arg),*) -> Result<Option<String>, Failed> { Ok(None) })*
    };
}

/// Only the label is kept: every other part of the probed value is skipped.
struct Skip<T>(T);

/// The probed object: the label found so far, whether the map key just seen is `name`, and
/// whether this level looks for it ([`Probe::Element`]).
struct Fields {
    label: Option<String>,
    key_is_name: bool,
    looking: bool,
}

impl ser::Serializer for Probe {
    type Ok = Option<String>;
    type Error = Failed;
    type SerializeSeq = Skip<()>;
    type SerializeTuple = Skip<()>;
    type SerializeTupleStruct = Skip<()>;
    type SerializeTupleVariant = Skip<()>;
    type SerializeMap = Skip<Fields>;
    type SerializeStruct = Skip<Fields>;
    type SerializeStructVariant = Skip<()>;

    no_label!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_char(char),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str)
    );

    fn serialize_str(self, v: &str) -> Result<Option<String>, Failed> {
        Ok((self == Probe::Name).then(|| v.to_string()))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Option<String>, Failed> {
        value.serialize(self)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        value: &T,
    ) -> Result<Option<String>, Failed> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _value: &T,
    ) -> Result<Option<String>, Failed> {
        // the object {variant: …} has no `name`
        Ok(None)
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Skip<()>, Failed> {
        Ok(Skip(()))
    }
    fn serialize_tuple(self, _len: usize) -> Result<Skip<()>, Failed> {
        Ok(Skip(()))
    }
    fn serialize_tuple_struct(self, _n: &'static str, _len: usize) -> Result<Skip<()>, Failed> {
        Ok(Skip(()))
    }
    fn serialize_tuple_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _len: usize,
    ) -> Result<Skip<()>, Failed> {
        Ok(Skip(()))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Skip<Fields>, Failed> {
        Ok(Skip(Fields {
            label: None,
            key_is_name: false,
            looking: self == Probe::Element,
        }))
    }
    fn serialize_struct(self, _n: &'static str, _len: usize) -> Result<Skip<Fields>, Failed> {
        self.serialize_map(None)
    }
    fn serialize_struct_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _len: usize,
    ) -> Result<Skip<()>, Failed> {
        Ok(Skip(()))
    }
}

/// The parts of a probed value that carry no label: accepted and ignored.
macro_rules! skip_compound {
    ($($tr:ident: $method:ident),*) => {
        $(impl ser::$tr for Skip<()> {
            type Ok = Option<String>;
            type Error = Failed;
            fn $method<T: Serialize + ?Sized>(&mut self, _value: &T) -> Result<(), Failed> {
                Ok(())
            }
            fn end(self) -> Result<Option<String>, Failed> {
                Ok(None)
            }
        })*
    };
}

skip_compound!(SerializeSeq: serialize_element, SerializeTuple: serialize_element,
    SerializeTupleStruct: serialize_field, SerializeTupleVariant: serialize_field);

impl ser::SerializeMap for Skip<()> {
    type Ok = Option<String>;
    type Error = Failed;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, _key: &T) -> Result<(), Failed> {
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, _value: &T) -> Result<(), Failed> {
        Ok(())
    }
    fn end(self) -> Result<Option<String>, Failed> {
        Ok(None)
    }
}

/// The probe's objects that carry no label (a struct variant's fields are one level down).
macro_rules! skip_fields {
    ($($tr:ident),*) => {
        $(impl ser::$tr for Skip<()> {
            type Ok = Option<String>;
            type Error = Failed;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                _key: &'static str,
                _value: &T,
            ) -> Result<(), Failed> {
                Ok(())
            }
            fn end(self) -> Result<Option<String>, Failed> {
                Ok(None)
            }
        })*
    };
}

skip_fields!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Skip<Fields> {
    type Ok = Option<String>;
    type Error = Failed;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Failed> {
        self.0.key_is_name = self.0.looking && key.serialize(KeyText).is_ok_and(|k| k == "name");
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
        if self.0.key_is_name {
            // a later `name` replaces an earlier one, as in a JSON object
            self.0.label = value.serialize(Probe::Name)?;
        }
        Ok(())
    }
    fn end(self) -> Result<Option<String>, Failed> {
        Ok(self.0.label)
    }
}

impl ser::SerializeStruct for Skip<Fields> {
    type Ok = Option<String>;
    type Error = Failed;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Failed> {
        if self.0.looking && key == "name" {
            self.0.label = value.serialize(Probe::Name)?;
        }
        Ok(())
    }
    fn end(self) -> Result<Option<String>, Failed> {
        Ok(self.0.label)
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Serialize;

    use super::visit_serialize;

    #[derive(Serialize)]
    struct Peak {
        #[serde(rename = "force_N")]
        force_n: f64,
        at: Option<f64>,
    }

    #[derive(Serialize)]
    enum Law {
        Ramp { peak: f64 },
        Held(f64),
        Pair(f64, bool),
        Off,
    }

    #[derive(Serialize)]
    struct Stage {
        peak: Peak,
        name: String,
        pass: bool,
        law: Law,
    }

    #[derive(Serialize)]
    struct Summary {
        landing: Peak,
        stages: Vec<Stage>,
        windows: Vec<Peak>,
        laws: Vec<Law>,
        state: [f64; 2],
        count: u32,
        offset: i64,
        note: String,
        nothing: Option<Peak>,
        extra: BTreeMap<String, f64>,
        #[serde(flatten)]
        flat: BTreeMap<String, f64>,
        warnings: Vec<String>,
    }

    fn summary() -> Summary {
        Summary {
            landing: Peak {
                force_n: 1.5,
                at: Some(2.0),
            },
            stages: vec![
                Stage {
                    peak: Peak {
                        force_n: 10.0,
                        at: None,
                    },
                    name: "drogue".into(),
                    pass: true,
                    law: Law::Ramp { peak: 3.0 },
                },
                Stage {
                    peak: Peak {
                        force_n: 20.0,
                        at: Some(f64::NAN),
                    },
                    name: "main".into(),
                    pass: false,
                    law: Law::Off,
                },
            ],
            windows: vec![Peak {
                force_n: 0.25,
                at: None,
            }],
            laws: vec![Law::Held(4.0), Law::Pair(5.0, true)],
            state: [7.0, -8.0],
            count: 3,
            offset: -4,
            note: "text".into(),
            nothing: None,
            extra: [("b".to_string(), 1.0), ("a".to_string(), 2.0)].into(),
            flat: [("top".to_string(), 9.0)].into(),
            warnings: vec!["one".into(), "two".into()],
        }
    }

    type Metrics = Vec<(String, u64, bool)>;

    fn sorted(mut m: Metrics) -> Metrics {
        m.sort();
        m
    }

    /// The same (name, value, is_check) as `metrics::visit` on the JSON value, and the warning
    /// count of the study's JSON path.
    #[test]
    fn the_walk_gives_the_metrics_of_the_json_value() {
        let s = summary();
        let mut walked = Metrics::new();
        let warnings = visit_serialize(&s, &mut |n, v, c| {
            walked.push((n.to_string(), v.to_bits(), c))
        })
        .unwrap();
        let value = serde_json::to_value(&s).unwrap();
        let mut from_json = Metrics::new();
        crate::metrics::visit(&value, &mut |n, v, c| {
            from_json.push((n.to_string(), v.to_bits(), c));
        });
        assert_eq!(sorted(walked.clone()), sorted(from_json));
        assert_eq!(warnings, 2);
        let names: Vec<&str> = walked.iter().map(|m| m.0.as_str()).collect();
        for expected in [
            "landing.force_N",
            "stages[drogue].peak.force_N",
            "stages[main].pass",
            "stages[drogue].law.Ramp.peak",
            "windows[0].force_N",
            "laws[0].Held",
            "laws[1].Pair[1]",
            "state[1]",
            "count",
            "offset",
            "extra.a",
            "top",
        ] {
            assert!(names.contains(&expected), "{expected} not in {names:?}");
        }
        assert!(
            !names
                .iter()
                .any(|n| n.contains("note") || n.contains("nothing"))
        );
    }
}
