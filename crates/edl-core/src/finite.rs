//! [`first_non_finite`]: the path of the first NaN or infinite number in any serializable value.
//!
//! edl's input contract (DESIGN.md §5) promises that no output ever holds a non-finite number:
//! JSON would silently turn it into `null`, a CSV into `inf`. The simulators check their
//! summaries with this walker before returning them, so that a run whose summary would hold a
//! non-finite number fails instead, naming the field (`stages[1].peak_force.force_N`). The walk
//! is a serde serializer that only looks at numbers (no text is produced, nothing is allocated
//! but the path stack), so it always sees every field a writer would see, including fields
//! added later.

use std::fmt;

use serde::Serialize;
use serde::ser;

/// The field path (serde names, `[i]` for sequence elements, `.` between fields) of the first
/// NaN or infinite `f32`/`f64` in `value`, and that number; `None` when every number is finite.
///
/// ```
/// #[derive(serde::Serialize)]
/// struct Peak { force_n: f64 }
/// #[derive(serde::Serialize)]
/// struct S { name: String, peaks: Vec<Peak> }
/// let s = S { name: "x".into(), peaks: vec![Peak { force_n: 1.0 }, Peak { force_n: f64::INFINITY }] };
/// let (path, v) = edl_core::finite::first_non_finite(&s).unwrap();
/// assert_eq!(path, "peaks[1].force_n");
/// assert!(v.is_infinite());
/// ```
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<(String, f64)> {
    let mut walker = Walker { path: Vec::new() };
    match value.serialize(&mut walker) {
        Ok(()) => None,
        Err(Found(v)) => Some((walker.path_string(), v)),
    }
}

/// One step of the path.
enum Seg {
    Field(&'static str),
    Index(usize),
}

struct Walker {
    path: Vec<Seg>,
}

impl Walker {
    fn path_string(&self) -> String {
        let mut s = String::new();
        for seg in &self.path {
            match seg {
                Seg::Field(name) => {
                    if !s.is_empty() {
                        s.push('.');
                    }
                    s.push_str(name);
                }
                Seg::Index(i) => s.push_str(&format!("[{i}]")),
            }
        }
        s
    }

    fn number(&mut self, v: f64) -> Result<(), Found> {
        if v.is_finite() { Ok(()) } else { Err(Found(v)) }
    }
}

/// The "error" that ends the walk at the first non-finite number (which it carries).
#[derive(Debug)]
struct Found(f64);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "non-finite number {}", self.0)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<M: fmt::Display>(_msg: M) -> Self {
        // Not a number problem: a serializer error of the value itself. Report it as NaN at
        // the current path (never happens for edl's plain-data summaries).
        Found(f64::NAN)
    }
}

/// Walks into a sequence or struct: elements push their index or field name.
struct Compound<'a> {
    walker: &'a mut Walker,
    index: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.walker.path.push(Seg::Index(self.index));
        value.serialize(&mut *self.walker)?;
        self.walker.path.pop();
        self.index += 1;
        Ok(())
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
        self.walker.path.push(Seg::Field(key));
        value.serialize(&mut *self.walker)?;
        self.walker.path.pop();
        Ok(())
    }
}

macro_rules! ignore {
    ($($name:ident: $ty:ty),*) => {
        $(fn $name(self, _v: $ty) -> Result<(), Found> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.number(v)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
    ) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.path.push(Seg::Field(variant));
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple(self, _len: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple_struct(self, _n: &'static str, _len: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_tuple_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'a>, Found> {
        self.path.push(Seg::Field(variant));
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_struct(self, _n: &'static str, _len: usize) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
    fn serialize_struct_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'a>, Found> {
        self.path.push(Seg::Field(variant));
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        self.walker.path.pop();
        Ok(())
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        // Keys are walked too (a number as a key is still a number in the output).
        key.serialize(&mut *self.walker)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.field(key, value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.field(key, value)
    }
    fn end(self) -> Result<(), Found> {
        self.walker.path.pop();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        #[serde(rename = "force_N")]
        force_n: f64,
        at: Option<f64>,
    }

    #[derive(Serialize)]
    enum Kind {
        Ramp { peak: f64 },
    }

    #[derive(Serialize)]
    struct Outer {
        name: String,
        inner: Vec<Inner>,
        state: [f64; 2],
        kind: Kind,
    }

    fn outer() -> Outer {
        Outer {
            name: "n".into(),
            inner: vec![
                Inner {
                    force_n: 1.0,
                    at: None,
                },
                Inner {
                    force_n: 2.0,
                    at: Some(3.0),
                },
            ],
            state: [0.0, 1.0],
            kind: Kind::Ramp { peak: 1.0 },
        }
    }

    #[test]
    fn finds_the_first_non_finite_number_by_path() {
        assert!(first_non_finite(&outer()).is_none());
        let mut o = outer();
        o.inner[1].at = Some(f64::NAN);
        let (path, v) = first_non_finite(&o).unwrap();
        assert_eq!(path, "inner[1].at");
        assert!(v.is_nan());
        let mut o = outer();
        o.inner[0].force_n = f64::INFINITY;
        o.state[1] = f64::NAN;
        assert_eq!(first_non_finite(&o).unwrap().0, "inner[0].force_N");
        let mut o = outer();
        o.state[1] = f64::NEG_INFINITY;
        assert_eq!(
            first_non_finite(&o).unwrap(),
            ("state[1]".to_string(), f64::NEG_INFINITY)
        );
        let mut o = outer();
        o.kind = Kind::Ramp {
            peak: f64::INFINITY,
        };
        assert_eq!(first_non_finite(&o).unwrap().0, "kind.Ramp.peak");
    }
}
