//! JSON without silent nulls.
//!
//! serde_json writes a non-finite `f64` (NaN, ±inf) as `null`, silently. edl's outputs never
//! hold a non-finite number (DESIGN.md §5), so every JSON output goes through
//! [`to_value`] / [`to_string_pretty`] here: they first walk the value with a serializer that
//! produces nothing and fails on the first non-finite number, naming its key path
//! (`stages[0].peak_force.force_N`), and only then hand the value to serde_json.

use std::fmt;

use serde::Serialize;
use serde::ser::{self, Impossible};

/// A non-finite number met while serializing (or another serializer error), with its key path.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFinite(pub String);

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NonFinite {}

impl ser::Error for NonFinite {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        NonFinite(msg.to_string())
    }
}

/// `value` as a JSON value; an error naming the key of the first non-finite number.
pub fn to_value<T: Serialize + ?Sized>(value: &T) -> Result<serde_json::Value, NonFinite> {
    value.serialize(Checker(String::new()))?;
    serde_json::to_value(value).map_err(|e| NonFinite(e.to_string()))
}

/// `value` as pretty JSON text ending in a newline; an error naming the key of the first
/// non-finite number.
pub fn to_string_pretty<T: Serialize + ?Sized>(value: &T) -> Result<String, NonFinite> {
    value.serialize(Checker(String::new()))?;
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| NonFinite(e.to_string()))
}

/// The checking serializer: its state is the key path of the value it is given.
struct Checker(String);

impl Checker {
    fn float(self, x: f64) -> Result<(), NonFinite> {
        if x.is_finite() {
            Ok(())
        } else {
            let key = if self.0.is_empty() {
                "(the value)"
            } else {
                &self.0
            };
            Err(NonFinite(format!(
                "`{key}` is {}: a non-finite number cannot be written to JSON",
                edl_core::limits::format_number(x)
            )))
        }
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// Every compound value (sequence, map, struct, variant) of [`Checker`].
struct Compound {
    path: String,
    index: usize,
    key: String,
}

impl Compound {
    fn new(path: String) -> Self {
        Compound {
            path,
            index: 0,
            key: String::new(),
        }
    }

    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
        let path = format!("{}[{}]", self.path, self.index);
        self.index += 1;
        value.serialize(Checker(path))
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &str, value: &T) -> Result<(), NonFinite> {
        value.serialize(Checker(join(&self.path, key)))
    }
}

macro_rules! ok_scalars {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, _: $ty) -> Result<(), NonFinite> { Ok(()) })*
    };
}

impl ser::Serializer for Checker {
    type Ok = ();
    type Error = NonFinite;
    type SerializeSeq = Compound;
    type SerializeTuple = Compound;
    type SerializeTupleStruct = Compound;
    type SerializeTupleVariant = Compound;
    type SerializeMap = Compound;
    type SerializeStruct = Compound;
    type SerializeStructVariant = Compound;

    ok_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_i128: i128, serialize_u8: u8, serialize_u16: u16,
        serialize_u32: u32, serialize_u64: u64, serialize_u128: u128, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, x: f32) -> Result<(), NonFinite> {
        self.float(f64::from(x))
    }
    fn serialize_f64(self, x: f64) -> Result<(), NonFinite> {
        self.float(x)
    }
    fn serialize_none(self) -> Result<(), NonFinite> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), NonFinite> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), NonFinite> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), NonFinite> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &str) -> Result<(), NonFinite> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), NonFinite> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), NonFinite> {
        value.serialize(Checker(join(&self.0, variant)))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound, NonFinite> {
        Ok(Compound::new(self.0))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound, NonFinite> {
        Ok(Compound::new(self.0))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound, NonFinite> {
        Ok(Compound::new(self.0))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound, NonFinite> {
        Ok(Compound::new(join(&self.0, variant)))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound, NonFinite> {
        Ok(Compound::new(self.0))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound, NonFinite> {
        Ok(Compound::new(self.0))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound, NonFinite> {
        Ok(Compound::new(join(&self.0, variant)))
    }
}

impl ser::SerializeSeq for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
        self.element(value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
        self.element(value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
        self.element(value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
        self.element(value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

impl ser::SerializeMap for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), NonFinite> {
        // Keys are strings or numbers in JSON; their text names the entry.
        self.key = key.serialize(KeyText)?;
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NonFinite> {
        let key = std::mem::take(&mut self.key);
        self.field(&key, value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NonFinite> {
        self.field(key, value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NonFinite> {
        self.field(key, value)
    }
    fn end(self) -> Result<(), NonFinite> {
        Ok(())
    }
}

/// The text of a map key (strings, integers, booleans, chars, unit variants); other keys
/// cannot be written to JSON and are reported.
struct KeyText;

macro_rules! key_display {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, v: $ty) -> Result<String, NonFinite> { Ok(v.to_string()) })*
    };
}

impl ser::Serializer for KeyText {
    type Ok = String;
    type Error = NonFinite;
    type SerializeSeq = Impossible<String, NonFinite>;
    type SerializeTuple = Impossible<String, NonFinite>;
    type SerializeTupleStruct = Impossible<String, NonFinite>;
    type SerializeTupleVariant = Impossible<String, NonFinite>;
    type SerializeMap = Impossible<String, NonFinite>;
    type SerializeStruct = Impossible<String, NonFinite>;
    type SerializeStructVariant = Impossible<String, NonFinite>;

    key_display!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_i128: i128, serialize_u8: u8, serialize_u16: u16,
        serialize_u32: u32, serialize_u64: u64, serialize_u128: u128, serialize_char: char,
        serialize_str: &str, serialize_f32: f32, serialize_f64: f64);

    fn serialize_bytes(self, _: &[u8]) -> Result<String, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_none(self) -> Result<String, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<String, NonFinite> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<String, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<String, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<String, NonFinite> {
        Ok(variant.to_string())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<String, NonFinite> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<String, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, NonFinite> {
        Err(not_a_key())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, NonFinite> {
        Err(not_a_key())
    }
}

fn not_a_key() -> NonFinite {
    NonFinite("a map key that is not a string or a number cannot be written to JSON".into())
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Serialize;

    use super::*;

    #[derive(Serialize)]
    struct Peak {
        force_n: f64,
    }

    #[derive(Serialize)]
    struct Stage {
        name: String,
        peak: Option<Peak>,
    }

    #[derive(Serialize)]
    enum Trigger {
        Altitude { altitude_m: f64 },
    }

    #[derive(Serialize)]
    struct Summary {
        speed: f64,
        stages: Vec<Stage>,
        trigger: Trigger,
        extra: BTreeMap<String, f32>,
    }

    fn summary() -> Summary {
        Summary {
            speed: 13.6,
            stages: vec![
                Stage {
                    name: "drogue".into(),
                    peak: None,
                },
                Stage {
                    name: "main".into(),
                    peak: Some(Peak { force_n: 3900.0 }),
                },
            ],
            trigger: Trigger::Altitude { altitude_m: 800.0 },
            extra: BTreeMap::from([("a".to_string(), 1.0)]),
        }
    }

    #[test]
    fn finite_values_pass_unchanged() {
        let s = summary();
        assert_eq!(to_value(&s).ok(), serde_json::to_value(&s).ok());
        let text = to_string_pretty(&s).unwrap_or_default();
        assert!(text.ends_with("}\n") && text.contains("3900.0"), "{text}");
    }

    #[test]
    fn non_finite_values_name_their_key() {
        let mut s = summary();
        if let Some(p) = s.stages[1].peak.as_mut() {
            p.force_n = f64::INFINITY;
        }
        assert_eq!(
            to_value(&s).unwrap_err().0,
            "`stages[1].peak.force_n` is inf: a non-finite number cannot be written to JSON"
        );
        let mut s = summary();
        s.trigger = Trigger::Altitude {
            altitude_m: f64::NAN,
        };
        assert!(
            to_string_pretty(&s)
                .unwrap_err()
                .0
                .starts_with("`trigger.Altitude.altitude_m` is NaN")
        );
        let mut s = summary();
        s.extra.insert("b".into(), f32::NEG_INFINITY);
        assert!(to_value(&s).unwrap_err().0.starts_with("`extra.b` is -inf"));
        assert!(
            to_value(&f64::NAN)
                .unwrap_err()
                .0
                .starts_with("`(the value)`")
        );
    }
}
