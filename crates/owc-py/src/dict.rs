//! A case dict to the engine's [`owc_core::case::CaseFile`]: a strict serde deserializer over
//! Python objects that knows where it is, so every wrong value is reported with its full field
//! path (`body.mass_kg`, `hydrodynamics.polygons.pieces[0][2]`) and the rule.
//!
//! Strict where Python is lenient: a bool is not a number (Python would take `True` as 1), a
//! float is not a count, text is not a bool. numpy arrays are taken as lists, numpy scalars
//! as numbers, `os.PathLike` values as str. Integers beyond the target type become a `ValueError`, never an `OverflowError`.
//! Wrong kinds of value raise `TypeError`; right kind, wrong value (out of range, wrong
//! length, unknown or missing field, unknown variant) raise `ValueError`.

use std::fmt::{self, Display};

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::de::{self, DeserializeSeed, IntoDeserializer, Unexpected, Visitor};

/// One step of a field path.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Whether the value was of the wrong kind or of the right kind with a wrong value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Type,
    Value,
}

/// A conversion failure: what, where (path from the point it was raised), and for type errors
/// the offending value as serde describes it (to find it again in buffered maps).
#[derive(Debug)]
pub struct Fault {
    kind: Kind,
    path: Vec<Step>,
    message: String,
    unexpected: Option<String>,
}

impl Fault {
    fn new(kind: Kind, message: String) -> Fault {
        Fault {
            kind,
            path: Vec::new(),
            message,
            unexpected: None,
        }
    }

    fn within(mut self, step: Step) -> Fault {
        self.path.insert(0, step);
        self
    }

    fn python(error: PyErr) -> Fault {
        Fault::new(Kind::Type, error.to_string())
    }

    /// The field path, e.g. `hydrodynamics.polygons.pieces[0][2]`.
    fn path(&self) -> String {
        let mut text = String::new();
        for step in &self.path {
            match step {
                Step::Key(key) => {
                    if !text.is_empty() {
                        text.push('.');
                    }
                    text.push_str(key);
                }
                Step::Index(i) => text.push_str(&format!("[{i}]")),
            }
        }
        text
    }

    /// The argument path in Python's spelling, e.g. `modes["piston"]`, `rotational_modes[0]`.
    fn argument_path(&self, argument: &str) -> String {
        let mut text = argument.to_string();
        for step in &self.path {
            match step {
                Step::Key(key) => text.push_str(&format!("[{key:?}]")),
                Step::Index(i) => text.push_str(&format!("[{i}]")),
            }
        }
        text
    }

    /// The Python exception for a function argument: ``function: `argument[…]`: message``.
    pub fn into_argument_py(self, function: &str, argument: &str) -> PyErr {
        let message = format!("{function}: `{}`: {}", self.argument_path(argument), self.message);
        match self.kind {
            Kind::Type => PyTypeError::new_err(message),
            Kind::Value => PyValueError::new_err(message),
        }
    }

    /// The Python exception, its message prefixed with `origin` (the `<dict>` pseudo-file).
    pub fn into_py(self, origin: &str) -> PyErr {
        let message = if self.path.is_empty() {
            format!("{origin}: {}", self.message)
        } else {
            format!("{origin}: field `{}`: {}", self.path(), self.message)
        };
        match self.kind {
            Kind::Type => PyTypeError::new_err(message),
            Kind::Value => PyValueError::new_err(message),
        }
    }
}

impl Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path(), self.message)
    }
}

impl std::error::Error for Fault {}

impl de::Error for Fault {
    fn custom<T: Display>(message: T) -> Fault {
        Fault::new(Kind::Value, message.to_string())
    }

    fn invalid_type(unexpected: Unexpected<'_>, expected: &dyn de::Expected) -> Fault {
        let mut fault = Fault::new(Kind::Type, format!("wrong type: expected {expected}, got {unexpected}"));
        fault.unexpected = Some(unexpected.to_string());
        fault
    }

    fn invalid_value(unexpected: Unexpected<'_>, expected: &dyn de::Expected) -> Fault {
        Fault::new(
            Kind::Value,
            format!("invalid value: expected {expected}, got {unexpected}"),
        )
    }

    fn invalid_length(length: usize, expected: &dyn de::Expected) -> Fault {
        Fault::new(
            Kind::Value,
            format!("wrong length: expected {expected}, got {length} elements"),
        )
    }

    fn unknown_variant(variant: &str, expected: &'static [&'static str]) -> Fault {
        Fault::new(
            Kind::Value,
            format!("unknown variant `{variant}`, expected one of {}", quoted(expected)),
        )
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Fault {
        // Raised while reading the key: the map access adds the key to the path.
        Fault::new(
            Kind::Value,
            format!("unknown field `{field}`, expected one of {}", quoted(expected)),
        )
    }

    fn missing_field(field: &'static str) -> Fault {
        Fault::new(Kind::Value, "missing field".to_string()).within(Step::Key(field.to_string()))
    }
}

fn quoted(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// numpy arrays as (nested) lists, numpy scalars as Python numbers, paths (`os.PathLike`, e.g.
/// a `pathlib.Path` for `hydrodynamics.table`) as str; anything else unchanged.
fn plain<'py>(value: &Bound<'py, PyAny>) -> Result<Bound<'py, PyAny>, Fault> {
    let os = value.py().import("os").map_err(Fault::python)?;
    if value
        .is_instance(&os.getattr("PathLike").map_err(Fault::python)?)
        .map_err(Fault::python)?
    {
        return os.call_method1("fspath", (value,)).map_err(Fault::python);
    }
    let numpy = value.py().import("numpy").map_err(Fault::python)?;
    let is = |name: &str| -> Result<bool, Fault> {
        let class = numpy.getattr(name).map_err(Fault::python)?;
        value.is_instance(&class).map_err(Fault::python)
    };
    if is("ndarray")? {
        value.call_method0("tolist").map_err(Fault::python)
    } else if is("generic")? && !value.is_instance_of::<PyFloat>() {
        // numpy.float64 is already a float; other numpy scalars (int64, bool_, float32) become
        // the Python number (or bool) they hold.
        value.call_method0("item").map_err(Fault::python)
    } else {
        Ok(value.clone())
    }
}

/// How serde names the Python value in a type error.
fn describe<'a>(value: &Bound<'_, PyAny>, text: &'a mut String) -> Unexpected<'a> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Unexpected::Bool(b.is_true());
    }
    if value.is_instance_of::<PyInt>() {
        if let Ok(i) = value.extract::<i64>() {
            return Unexpected::Signed(i);
        }
        return Unexpected::Other("an integer beyond 64 bits");
    }
    if let Ok(x) = value.cast::<PyFloat>() {
        return Unexpected::Float(x.value());
    }
    if let Ok(s) = value.cast::<PyString>() {
        *text = s.to_string();
        return Unexpected::Str(text);
    }
    if value.is_none() {
        return Unexpected::Other("None");
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        return Unexpected::Seq;
    }
    if value.is_instance_of::<PyDict>() {
        return Unexpected::Map;
    }
    *text = format!(
        "a Python {}",
        value.get_type().name().map(|n| n.to_string()).unwrap_or_default()
    );
    Unexpected::Other(text)
}

/// A Python value being deserialized.
pub struct Value<'py> {
    value: Bound<'py, PyAny>,
}

impl<'py> Value<'py> {
    /// Wraps a Python object (numpy values are made plain on the way).
    pub fn new(value: &Bound<'py, PyAny>) -> Result<Value<'py>, Fault> {
        Ok(Value { value: plain(value)? })
    }

    /// The type error for this value where `visitor` wanted something else.
    fn wrong_type_any<'de, V: Visitor<'de>>(&self, visitor: &V) -> Fault {
        let mut text = String::new();
        let unexpected = describe(&self.value, &mut text);
        let mut fault = <Fault as de::Error>::invalid_type(unexpected, visitor);
        if matches!(unexpected, Unexpected::Bool(_)) {
            fault.message.push_str(" (a bool is not a number here)");
        }
        fault
    }

    fn is_bool(&self) -> bool {
        self.value.is_instance_of::<PyBool>()
    }

    /// A Python int (not a bool) as i128, or an out-of-range fault.
    fn integer(&self, target: &str) -> Result<Option<i128>, Fault> {
        if self.is_bool() || !self.value.is_instance_of::<PyInt>() {
            return Ok(None);
        }
        match self.value.extract::<i128>() {
            Ok(i) => Ok(Some(i)),
            Err(_) => {
                let digits = self
                    .value
                    .str()
                    .map(|s| s.to_string().trim_start_matches('-').len())
                    .unwrap_or(0);
                Err(Fault::new(
                    Kind::Value,
                    format!("integer out of range: a {digits}-digit integer does not fit {target}"),
                ))
            }
        }
    }
}

/// An integer beyond its target type, printed compactly (`1.181e21`, not 22 digits).
fn out_of_range(value: i128, target: &str) -> Fault {
    Fault::new(
        Kind::Value,
        format!(
            "integer out of range: {} does not fit {target}",
            owc_core::error::Count(value as f64)
        ),
    )
}

macro_rules! integer_method {
    ($method:ident, $target:literal) => {
        fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
            match self.integer($target)? {
                Some(i) if i >= 0 => visitor.visit_u64(u64::try_from(i).map_err(|_| out_of_range(i, $target))?),
                Some(i) => visitor.visit_i64(i64::try_from(i).map_err(|_| out_of_range(i, $target))?),
                None => Err(self.wrong_type_any(&visitor)),
            }
        }
    };
}

impl<'de> de::Deserializer<'de> for Value<'_> {
    type Error = Fault;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        let value = &self.value;
        if let Ok(b) = value.cast::<PyBool>() {
            visitor.visit_bool(b.is_true())
        } else if value.is_instance_of::<PyInt>() {
            self.deserialize_i64(visitor)
        } else if value.is_instance_of::<PyFloat>() {
            self.deserialize_f64(visitor)
        } else if value.is_instance_of::<PyString>() {
            self.deserialize_str(visitor)
        } else if value.is_none() {
            visitor.visit_none()
        } else if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
            self.deserialize_seq(visitor)
        } else if value.is_instance_of::<PyDict>() {
            self.deserialize_map(visitor)
        } else {
            Err(self.wrong_type_any(&visitor))
        }
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        match self.value.cast::<PyBool>() {
            Ok(b) => visitor.visit_bool(b.is_true()),
            Err(_) => Err(self.wrong_type_any(&visitor)),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        if self.value.is_instance_of::<PyFloat>() {
            let x: f64 = self.value.extract().map_err(Fault::python)?;
            return visitor.visit_f64(x);
        }
        if !self.is_bool() && self.value.is_instance_of::<PyInt>() {
            return match self.value.extract::<f64>() {
                Ok(x) => visitor.visit_f64(x),
                Err(_) => {
                    let digits = self.value.str().map(|s| s.to_string().len()).unwrap_or(0);
                    Err(Fault::new(
                        Kind::Value,
                        format!("integer out of range: a {digits}-digit integer is too large for a float"),
                    ))
                }
            };
        }
        Err(self.wrong_type_any(&visitor))
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        self.deserialize_f64(visitor)
    }

    integer_method!(deserialize_u8, "u8");
    integer_method!(deserialize_u16, "u16");
    integer_method!(deserialize_u32, "u32");
    integer_method!(deserialize_u64, "u64");
    integer_method!(deserialize_i8, "i8");
    integer_method!(deserialize_i16, "i16");
    integer_method!(deserialize_i32, "i32");
    integer_method!(deserialize_i64, "i64");

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        match self.value.cast::<PyString>() {
            Ok(s) => visitor.visit_str(&s.to_cow().map_err(Fault::python)?),
            Err(_) => Err(self.wrong_type_any(&visitor)),
        }
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        self.deserialize_str(visitor)
    }

    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        self.deserialize_str(visitor)
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        self.deserialize_str(visitor)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        if self.value.is_none() {
            visitor.visit_none()
        } else {
            visitor.visit_some(self)
        }
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        let items: Vec<Bound<'_, PyAny>> = if let Ok(list) = self.value.cast::<PyList>() {
            list.iter().collect()
        } else if let Ok(tuple) = self.value.cast::<PyTuple>() {
            tuple.iter().collect()
        } else {
            return Err(self.wrong_type_any(&visitor));
        };
        let length = items.len();
        let expected = (&visitor as &dyn de::Expected).to_string();
        let mut access = Sequence {
            items: items.into_iter(),
            index: 0,
        };
        let value = visitor.visit_seq(&mut access)?;
        if access.index < length {
            return Err(Fault::new(
                Kind::Value,
                format!("wrong length: expected {expected}, got {length} elements"),
            ));
        }
        Ok(value)
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, _length: usize, visitor: V) -> Result<V::Value, Fault> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _length: usize,
        visitor: V,
    ) -> Result<V::Value, Fault> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        let dict = match self.value.cast::<PyDict>() {
            Ok(dict) => dict.clone(),
            Err(_) => return Err(self.wrong_type_any(&visitor)),
        };
        let mut entries = Vec::with_capacity(dict.len());
        for (key, value) in dict.iter() {
            let key = match key.cast::<PyString>() {
                Ok(k) => k.to_string(),
                Err(_) => {
                    return Err(Fault::new(
                        Kind::Type,
                        format!(
                            "keys must be str, got {} {}",
                            key.get_type().name().map(|n| n.to_string()).unwrap_or_default(),
                            key.repr().map(|r| r.to_string()).unwrap_or_default()
                        ),
                    ))
                }
            };
            entries.push((key, value));
        }
        visitor.visit_map(Entries {
            entries: entries.into_iter(),
            current: None,
        })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Fault> {
        self.deserialize_map(visitor)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Fault> {
        match self.value.cast::<PyString>() {
            Ok(s) => {
                let name = s.to_string();
                visitor.visit_enum(name.into_deserializer())
            }
            Err(_) => Err(self.wrong_type_any(&visitor)),
        }
    }

    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        if self.value.is_none() {
            visitor.visit_unit()
        } else {
            Err(self.wrong_type_any(&visitor))
        }
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(self, _name: &'static str, visitor: V) -> Result<V::Value, Fault> {
        self.deserialize_unit(visitor)
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(self, _name: &'static str, visitor: V) -> Result<V::Value, Fault> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        visitor.visit_unit()
    }

    fn deserialize_bytes<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        Err(self.wrong_type_any(&visitor))
    }

    fn deserialize_byte_buf<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        Err(self.wrong_type_any(&visitor))
    }
}

/// The elements of a list, each with its index in the path.
struct Sequence<'py, I: Iterator<Item = Bound<'py, PyAny>>> {
    items: I,
    index: usize,
}

impl<'de, 'py, I: Iterator<Item = Bound<'py, PyAny>>> de::SeqAccess<'de> for &mut Sequence<'py, I> {
    type Error = Fault;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, Fault> {
        let Some(item) = self.items.next() else {
            return Ok(None);
        };
        let index = self.index;
        self.index += 1;
        Value::new(&item)
            .and_then(|value| seed.deserialize(value))
            .map(Some)
            .map_err(|e| e.within(Step::Index(index)))
    }
}

/// The entries of a dict, each with its key in the path.
struct Entries<'py, I: Iterator<Item = (String, Bound<'py, PyAny>)>> {
    entries: I,
    current: Option<(String, Bound<'py, PyAny>)>,
}

impl<'de, 'py, I: Iterator<Item = (String, Bound<'py, PyAny>)>> de::MapAccess<'de> for Entries<'py, I> {
    type Error = Fault;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Fault> {
        let Some((key, value)) = self.entries.next() else {
            return Ok(None);
        };
        let parsed = seed
            .deserialize(key.as_str().into_deserializer())
            .map_err(|e: Fault| e.within(Step::Key(key.clone())))?;
        self.current = Some((key, value));
        Ok(Some(parsed))
    }

    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value, Fault> {
        let Some((key, value)) = self.current.take() else {
            return Err(<Fault as de::Error>::custom("value without a key"));
        };
        Value::new(&value)
            .and_then(|v| seed.deserialize(v))
            .map_err(|e| locate(e, &value).within(Step::Key(key)))
    }
}

/// A type error raised after serde buffered a whole table (internally tagged enums such as
/// `[pto]`) carries no path below it: find the one entry holding the offending value.
fn locate(mut fault: Fault, table: &Bound<'_, PyAny>) -> Fault {
    let (Some(unexpected), true) = (fault.unexpected.clone(), fault.path.is_empty()) else {
        return fault;
    };
    let Ok(dict) = table.cast::<PyDict>() else {
        return fault;
    };
    let matches: Vec<String> = dict
        .iter()
        .filter_map(|(k, v)| {
            let v = plain(&v).ok()?;
            let mut text = String::new();
            (describe(&v, &mut text).to_string() == unexpected).then(|| k.to_string())
        })
        .collect();
    if let [key] = matches.as_slice() {
        fault = fault.within(Step::Key(key.clone()));
        if fault.message.contains("boolean") && !fault.message.contains("a bool is not") {
            fault.message.push_str(" (a bool is not a number here)");
        }
    }
    fault
}

/// Deserializes a case dict into the engine's case-file mirror.
pub fn case_file(data: &Bound<'_, PyAny>) -> Result<owc_core::case::CaseFile, Fault> {
    if !data.is_instance_of::<PyDict>() {
        let mut text = String::new();
        let unexpected = describe(data, &mut text).to_string();
        return Err(Fault::new(
            Kind::Type,
            format!("expected a dict with the fields of a case file, got {unexpected}"),
        ));
    }
    serde::Deserialize::deserialize(Value::new(data)?)
}
