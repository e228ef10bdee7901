//! Is every number in a value finite? [`first_non_finite`] walks any `Serialize` value
//! (a model, an FMU state) the way serde sees it and names the first `f32`/`f64` that is
//! NaN or infinite by its path (`model.system.bundle.fibers[3].chord`). The FMU-state
//! checks of `DeserializeFMUstate` use it on every model: a NaN that well-formed bytes
//! carry into a model is refused before a step can trip over it.

use std::fmt;

use serde::Serialize;
use serde::ser;

/// The path and value of the first non-finite number in `value`, or `None` when every
/// number is finite. `root` starts the path.
pub fn first_non_finite<T: Serialize + ?Sized>(root: &str, value: &T) -> Option<(String, f64)> {
    let mut w = Walker {
        path: root.to_string(),
        counters: Vec::new(),
    };
    match value.serialize(&mut w) {
        Ok(()) => None,
        Err(Found::NonFinite(path, x)) => Some((path, x)),
        // A value that cannot be serialized has no number to find.
        Err(Found::Other(_)) => None,
    }
}

/// What stops the walk: the non-finite number found, or a serialization error.
#[derive(Debug)]
enum Found {
    NonFinite(String, f64),
    Other(String),
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Found::NonFinite(p, x) => write!(f, "{p} = {x}"),
            Found::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Found::Other(msg.to_string())
    }
}

/// The walk: the path to the value being visited, and the element counter of each
/// sequence or map it is in.
struct Walker {
    path: String,
    counters: Vec<usize>,
}

impl Walker {
    fn float(&self, x: f64) -> Result<(), Found> {
        if x.is_finite() {
            Ok(())
        } else {
            Err(Found::NonFinite(self.path.clone(), x))
        }
    }

    /// Visits `value` at `path` + `segment`.
    fn visit<T: Serialize + ?Sized>(
        &mut self,
        segment: fmt::Arguments,
        value: &T,
    ) -> Result<(), Found> {
        let len = self.path.len();
        fmt::Write::write_fmt(&mut self.path, segment).expect("a String takes any text");
        let r = value.serialize(&mut *self);
        self.path.truncate(len);
        r
    }

    /// Visits the next element of the innermost sequence.
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let i = self.counters.last().copied().unwrap_or(0);
        if let Some(c) = self.counters.last_mut() {
            *c += 1;
        }
        self.visit(format_args!("[{i}]"), value)
    }

    fn open(&mut self) -> Result<&mut Self, Found> {
        self.counters.push(0);
        Ok(self)
    }

    fn close(&mut self) -> Result<(), Found> {
        self.counters.pop();
        Ok(())
    }
}

impl ser::Serializer for &mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn serialize_bool(self, _: bool) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_f32(self, x: f32) -> Result<(), Found> {
        self.float(x as f64)
    }
    fn serialize_f64(self, x: f64) -> Result<(), Found> {
        self.float(x)
    }
    fn serialize_char(self, _: char) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Found> {
        Ok(())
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
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.visit(format_args!("::{variant}"), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Found> {
        self.open()
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Found> {
        self.open()
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Found> {
        self.open()
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Found> {
        self.open()
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Found> {
        self.open()
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Found> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Found> {
        Ok(self)
    }
}

/// The compound serializers whose parts are positions (`[i]`): each part is the next
/// element.
macro_rules! positional {
    ($($name:ident :: $method:ident),*) => {$(
        impl ser::$name for &mut Walker {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.element(value)
            }
            fn end(self) -> Result<(), Found> {
                self.close()
            }
        }
    )*};
}

positional!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for &mut Walker {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        // A key is named by the entry's position; its numbers are checked too.
        let i = self.counters.last().copied().unwrap_or(0);
        self.visit(format_args!("{{key {i}}}"), key)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        self.close()
    }
}

/// The compound serializers whose parts are named fields (`.name`).
macro_rules! named {
    ($($name:ident),*) => {$(
        impl ser::$name for &mut Walker {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Found> {
                self.visit(format_args!(".{key}"), value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}

named!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        xs: Vec<f64>,
        n: Option<f32>,
    }

    #[derive(Serialize)]
    enum Kind {
        Sine { amplitude: f64 },
    }

    #[derive(Serialize)]
    struct Outer {
        a: f64,
        inner: Vec<Inner>,
        kind: Kind,
        pair: (u8, f64),
    }

    fn outer() -> Outer {
        Outer {
            a: 1.0,
            inner: vec![
                Inner {
                    xs: vec![0.0, 1.0],
                    n: None,
                },
                Inner {
                    xs: vec![2.0, 3.0, 4.0],
                    n: Some(1.0),
                },
            ],
            kind: Kind::Sine { amplitude: 0.2 },
            pair: (1, 2.0),
        }
    }

    #[test]
    fn finds_the_first_non_finite_number_by_its_path() {
        assert_eq!(first_non_finite("s", &outer()), None);
        let mut o = outer();
        o.inner[1].xs[2] = f64::NAN;
        let (p, x) = first_non_finite("s", &o).unwrap();
        assert_eq!(p, "s.inner[1].xs[2]");
        assert!(x.is_nan());
        let mut o = outer();
        o.inner[1].n = Some(f32::INFINITY);
        assert_eq!(
            first_non_finite("s", &o),
            Some(("s.inner[1].n".to_string(), f64::INFINITY))
        );
        let mut o = outer();
        o.kind = Kind::Sine {
            amplitude: f64::NEG_INFINITY,
        };
        assert_eq!(first_non_finite("s", &o).unwrap().0, "s.kind.amplitude");
        let mut o = outer();
        o.pair.1 = f64::NAN;
        assert_eq!(first_non_finite("s", &o).unwrap().0, "s.pair[1]");
    }
}
