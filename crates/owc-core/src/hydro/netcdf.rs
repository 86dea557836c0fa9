//! NetCDF files as owc reads and writes them: a flat list of named variables over named
//! dimensions, numbers as f64 and text as strings, with their attributes (the data model both
//! NetCDF3 and the NetCDF4 files of xarray share; groups, user types and unlimited growth are not
//! needed for BEM output).
//!
//! - NetCDF3 (classic `CDF\x01` and 64-bit offset `CDF\x02`, the format of Unidata's
//!   specification "The NetCDF Classic Format"), read and written here: big-endian, a header of
//!   dimensions, global attributes and variables, then each variable's values at its `begin`
//!   offset (record variables interleaved per record). A `char` variable is text: its last
//!   dimension is the string length (xarray's `string5` …), trailing NULs dropped.
//! - NetCDF4 is HDF5; the sibling module `netcdf4` reads it into the same [`Dataset`] (the
//!   Capytaine reader picks one by [`netcdf_kind`]).
//!
//! Errors name the file and the byte offset or the variable (exit 2 from the CLI).

use std::path::Path;

use crate::error::{Error, Number, Result};

/// A NetCDF dataset: its variables and global attributes, in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dataset {
    /// Variables (coordinates and data alike).
    pub variables: Vec<Variable>,
    /// Global attributes.
    pub attributes: Vec<(String, Attribute)>,
}

/// One variable: its dimensions (name, length), values in row-major (C) order, attributes.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Name.
    pub name: String,
    /// Dimensions, outermost first: (name, length). Empty for a scalar.
    pub dimensions: Vec<(String, usize)>,
    /// The values, as many as the product of the dimension lengths.
    pub values: Values,
    /// Attributes (`units`, `long_name`, …).
    pub attributes: Vec<(String, Attribute)>,
}

/// The values of a variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Numbers of any numeric type, as f64.
    Numbers(Vec<f64>),
    /// Strings (a `char` array over its last dimension, or NetCDF4 strings).
    Text(Vec<String>),
}

/// An attribute value.
#[derive(Debug, Clone, PartialEq)]
pub enum Attribute {
    /// Numbers.
    Numbers(Vec<f64>),
    /// Text.
    Text(String),
}

impl Dataset {
    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The names of the variables, for messages.
    pub fn variable_names(&self) -> String {
        self.variables
            .iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Variable {
    /// A variable of numbers over `dimensions`.
    pub fn numbers(name: &str, dimensions: &[(&str, usize)], values: Vec<f64>) -> Variable {
        Variable {
            name: name.into(),
            dimensions: dimensions.iter().map(|&(d, n)| (d.to_string(), n)).collect(),
            values: Values::Numbers(values),
            attributes: Vec::new(),
        }
    }

    /// A one-dimensional variable of strings over the dimension of its own name.
    pub fn text_coordinate(name: &str, values: Vec<String>) -> Variable {
        Variable {
            name: name.into(),
            dimensions: vec![(name.to_string(), values.len())],
            values: Values::Text(values),
            attributes: Vec::new(),
        }
    }

    /// The same variable with an attribute added.
    pub fn with_text_attribute(mut self, name: &str, value: &str) -> Variable {
        self.attributes.push((name.into(), Attribute::Text(value.into())));
        self
    }

    /// The dimension names, for messages.
    pub fn dimension_names(&self) -> Vec<&str> {
        self.dimensions.iter().map(|d| d.0.as_str()).collect()
    }

    /// Position of a dimension.
    pub fn dimension_index(&self, name: &str) -> Option<usize> {
        self.dimensions.iter().position(|d| d.0 == name)
    }
}

/// Which kind of NetCDF a file is, from its first bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetcdfKind {
    /// NetCDF3 classic (`CDF\x01`) or 64-bit offset (`CDF\x02`).
    Netcdf3,
    /// NetCDF4 (an HDF5 file).
    Netcdf4,
}

/// The HDF5 signature (NetCDF4 files start with it, or have it at 512, 1024, … after a user block).
pub(crate) const HDF5_SIGNATURE: [u8; 8] = [0x89, b'H', b'D', b'F', b'\r', b'\n', 0x1a, b'\n'];

/// The kind of a NetCDF file from its first bytes, if it is one.
pub fn netcdf_kind(bytes: &[u8]) -> Option<NetcdfKind> {
    if bytes.starts_with(b"CDF") {
        return Some(NetcdfKind::Netcdf3);
    }
    // HDF5 looks for its signature at 0, 512, 1024, 2048, …
    let mut at = 0usize;
    while at + HDF5_SIGNATURE.len() <= bytes.len() {
        if bytes[at..at + HDF5_SIGNATURE.len()] == HDF5_SIGNATURE {
            return Some(NetcdfKind::Netcdf4);
        }
        at = if at == 0 { 512 } else { at * 2 };
    }
    None
}

/// A fault at a byte offset of a binary file.
pub(crate) fn parse_error(origin: &Path, offset: usize, message: String) -> Error {
    Error::Parse {
        file: origin.to_path_buf(),
        message: format!("byte {offset}: {message}"),
    }
}

/// A fault in a named variable of a binary file.
pub(crate) fn variable_error(origin: &Path, variable: &str, message: String) -> Error {
    Error::Parse {
        file: origin.to_path_buf(),
        message: format!("variable `{}`: {message}", super::modes::excerpt(variable)),
    }
}

// NetCDF3 header tags and types (The NetCDF Classic Format specification).
const NC_DIMENSION: u32 = 0x0A;
const NC_VARIABLE: u32 = 0x0B;
const NC_ATTRIBUTE: u32 = 0x0C;
const NC_BYTE: u32 = 1;
const NC_CHAR: u32 = 2;
const NC_SHORT: u32 = 3;
const NC_INT: u32 = 4;
const NC_FLOAT: u32 = 5;
const NC_DOUBLE: u32 = 6;
/// `numrecs` of a file being written by a streaming writer: the count is not known.
const STREAMING: u32 = 0xFFFF_FFFF;

/// Bytes of one value of a NetCDF3 type.
fn type_size(nc_type: u32) -> Option<usize> {
    match nc_type {
        NC_BYTE | NC_CHAR => Some(1),
        NC_SHORT => Some(2),
        NC_INT | NC_FLOAT => Some(4),
        NC_DOUBLE => Some(8),
        _ => None,
    }
}

/// A cursor over the bytes of a NetCDF3 file; every read checks the end of the file.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
    origin: &'a Path,
}

impl<'a> Cursor<'a> {
    fn error(&self, at: usize, message: String) -> Error {
        parse_error(self.origin, at, message)
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8]> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                self.error(
                    self.at,
                    format!(
                        "the file ends inside {what} ({n} bytes needed, {} left)",
                        self.bytes.len() - self.at
                    ),
                )
            })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u32(&mut self, what: &str) -> Result<u32> {
        let b = self.take(4, what)?;
        Ok(u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn u64(&mut self, what: &str) -> Result<u64> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_be_bytes(a))
    }

    /// A count that must fit in what is left of the file at `unit` bytes each.
    fn count(&mut self, what: &str, unit: usize) -> Result<usize> {
        let at = self.at;
        let n = self.u32(what)? as usize;
        let left = self.bytes.len() - self.at;
        if n.saturating_mul(unit.max(1)) > left {
            return Err(self.error(
                at,
                format!("{what} is {n}, more than the {left} bytes left in the file can hold"),
            ));
        }
        Ok(n)
    }

    fn skip_padding(&mut self, n: usize, what: &str) -> Result<()> {
        let padding = (4 - n % 4) % 4;
        self.take(padding, what).map(|_| ())
    }

    fn name(&mut self, what: &str) -> Result<String> {
        let at = self.at;
        let n = self.count(&format!("the length of {what}"), 1)?;
        let bytes = self.take(n, what)?;
        let name = std::str::from_utf8(bytes)
            .map_err(|_| self.error(at, format!("{what} is not UTF-8 text")))?
            .to_string();
        self.skip_padding(n, what)?;
        Ok(name)
    }

    /// A list header: `ABSENT` (two zero words) or `tag` and a count.
    fn list(&mut self, tag: u32, what: &str) -> Result<usize> {
        let at = self.at;
        let found = self.u32(what)?;
        let n = self.count(&format!("the number of {what}"), 4)?;
        if found == tag || (found == 0 && n == 0) {
            Ok(if found == 0 { 0 } else { n })
        } else {
            Err(self.error(
                at,
                format!("expected the {what} list (tag {tag:#x}) or ABSENT, found tag {found:#x}"),
            ))
        }
    }

    fn attributes(&mut self, what: &str) -> Result<Vec<(String, Attribute)>> {
        let n = self.list(NC_ATTRIBUTE, what)?;
        let mut attributes = Vec::with_capacity(n);
        for _ in 0..n {
            let name = self.name("an attribute name")?;
            let at = self.at;
            let nc_type = self.u32("an attribute type")?;
            let size = type_size(nc_type).ok_or_else(|| {
                self.error(
                    at,
                    format!(
                        "attribute `{}` has type {nc_type}, not a NetCDF3 type (1–6)",
                        super::modes::excerpt(&name)
                    ),
                )
            })?;
            let count = self.count(
                &format!("the length of attribute `{}`", super::modes::excerpt(&name)),
                size,
            )?;
            let bytes = self.take(count * size, "an attribute value")?;
            self.skip_padding(count * size, "an attribute value")?;
            let value = if nc_type == NC_CHAR {
                Attribute::Text(text_of(bytes))
            } else {
                Attribute::Numbers(numbers_of(bytes, nc_type))
            };
            attributes.push((name, value));
        }
        Ok(attributes)
    }
}

/// Text of a `char` array: UTF-8 (lossy), trailing NULs dropped.
fn text_of(bytes: &[u8]) -> String {
    let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |p| p + 1);
    String::from_utf8_lossy(&bytes[..end]).into_owned()
}

/// Big-endian numbers of a numeric NetCDF3 type, as f64.
fn numbers_of(bytes: &[u8], nc_type: u32) -> Vec<f64> {
    match nc_type {
        NC_BYTE => bytes.iter().map(|&b| f64::from(b as i8)).collect(),
        NC_SHORT => bytes
            .chunks_exact(2)
            .map(|c| f64::from(i16::from_be_bytes([c[0], c[1]])))
            .collect(),
        NC_INT => bytes
            .chunks_exact(4)
            .map(|c| f64::from(i32::from_be_bytes([c[0], c[1], c[2], c[3]])))
            .collect(),
        NC_FLOAT => bytes
            .chunks_exact(4)
            .map(|c| f64::from(f32::from_be_bytes([c[0], c[1], c[2], c[3]])))
            .collect(),
        _ => bytes
            .chunks_exact(8)
            .map(|c| {
                let mut a = [0u8; 8];
                a.copy_from_slice(c);
                f64::from_be_bytes(a)
            })
            .collect(),
    }
}

/// A variable's header entry, before its values are read.
struct VariableHeader {
    name: String,
    dimension_ids: Vec<usize>,
    attributes: Vec<(String, Attribute)>,
    nc_type: u32,
    vsize: usize,
    begin: usize,
    header_offset: usize,
}

/// Parses a NetCDF3 file (classic or 64-bit offset); `origin` names it in messages.
pub fn parse_netcdf3(bytes: &[u8], origin: &Path) -> Result<Dataset> {
    let mut c = Cursor { bytes, at: 0, origin };
    let magic = c.take(4, "the magic number `CDF` and version")?;
    let offset_words = match (&magic[..3], magic[3]) {
        (b"CDF", 1) => 4,
        (b"CDF", 2) => 8,
        (b"CDF", 5) => {
            return Err(c.error(
                3,
                "CDF-5 (NetCDF 64-bit data) is not read; write NETCDF3_64BIT_OFFSET or NETCDF4".into(),
            ))
        }
        (b"CDF", v) => {
            return Err(c.error(
                3,
                format!("NetCDF3 version {v} is not 1 (classic) or 2 (64-bit offset)"),
            ))
        }
        _ => return Err(c.error(0, "not a NetCDF3 file: it does not start with `CDF`".into())),
    };
    let numrecs_at = c.at;
    let numrecs = c.u32("the number of records")?;
    if numrecs == STREAMING {
        return Err(c.error(
            numrecs_at,
            "the number of records is STREAMING (a file still being written); write it again closed".into(),
        ));
    }
    let numrecs = numrecs as usize;

    let n_dimensions = c.list(NC_DIMENSION, "dimensions")?;
    let mut dimensions: Vec<(String, usize)> = Vec::with_capacity(n_dimensions);
    let mut record_dimension = None;
    for k in 0..n_dimensions {
        let name = c.name("a dimension name")?;
        let at = c.at;
        let length = c.u32("a dimension length")? as usize;
        if length == 0 {
            if record_dimension.is_some() {
                return Err(c.error(
                    at,
                    format!(
                        "dimension `{}` is a second unlimited (record) dimension",
                        super::modes::excerpt(&name)
                    ),
                ));
            }
            record_dimension = Some(k);
        }
        dimensions.push((name, if length == 0 { numrecs } else { length }));
    }
    let attributes = c.attributes("global attributes")?;

    let n_variables = c.list(NC_VARIABLE, "variables")?;
    let mut headers = Vec::with_capacity(n_variables);
    for _ in 0..n_variables {
        let header_offset = c.at;
        let name = c.name("a variable name")?;
        let rank = c.count(&format!("the rank of variable `{}`", super::modes::excerpt(&name)), 4)?;
        let mut dimension_ids = Vec::with_capacity(rank);
        for _ in 0..rank {
            let at = c.at;
            let id = c.u32("a dimension id")? as usize;
            if id >= dimensions.len() {
                return Err(c.error(
                    at,
                    format!(
                        "variable `{}` names dimension {id}; the file has {}",
                        super::modes::excerpt(&name),
                        dimensions.len()
                    ),
                ));
            }
            dimension_ids.push(id);
        }
        let attributes = c.attributes("variable attributes")?;
        let at = c.at;
        let nc_type = c.u32("a variable type")?;
        if type_size(nc_type).is_none() {
            return Err(c.error(
                at,
                format!(
                    "variable `{}` has type {nc_type}, not a NetCDF3 type (1–6)",
                    super::modes::excerpt(&name)
                ),
            ));
        }
        let vsize = c.u32("a variable size")? as usize;
        let begin = if offset_words == 4 {
            c.u32("a variable offset")? as u64
        } else {
            c.u64("a variable offset")?
        };
        headers.push(VariableHeader {
            name,
            dimension_ids,
            attributes,
            nc_type,
            vsize,
            begin: usize::try_from(begin).unwrap_or(usize::MAX),
            header_offset,
        });
    }

    let is_record = |h: &VariableHeader| h.dimension_ids.first().is_some_and(|&d| Some(d) == record_dimension);
    let record_variables: Vec<&VariableHeader> = headers.iter().filter(|h| is_record(h)).collect();
    // One record holds a slab of every record variable, each padded to 4 bytes, except when there
    // is a single record variable (the specification's special case: no padding).
    let slab_bytes = |h: &VariableHeader| -> usize {
        let size = type_size(h.nc_type).unwrap_or(1);
        h.dimension_ids[1..]
            .iter()
            .fold(size, |acc, &d| acc.saturating_mul(dimensions[d].1))
    };
    let record_size = if record_variables.len() == 1 {
        slab_bytes(record_variables[0])
    } else {
        record_variables
            .iter()
            .map(|h| slab_bytes(h).div_ceil(4) * 4)
            .fold(0usize, usize::saturating_add)
    };

    let mut variables = Vec::with_capacity(headers.len());
    for h in &headers {
        let size = type_size(h.nc_type).unwrap_or(1);
        let shape: Vec<(String, usize)> = h.dimension_ids.iter().map(|&d| dimensions[d].clone()).collect();
        let count = shape.iter().fold(1usize, |acc, d| acc.saturating_mul(d.1));
        let bytes_needed = count.saturating_mul(size);
        let data = if is_record(h) {
            let slab = slab_bytes(h);
            let mut data = Vec::with_capacity(bytes_needed.min(bytes.len()));
            for r in 0..numrecs {
                let start = h.begin.saturating_add(r.saturating_mul(record_size));
                data.extend_from_slice(value_bytes(bytes, start, slab, origin, h)?);
            }
            data
        } else {
            value_bytes(bytes, h.begin, bytes_needed, origin, h)?.to_vec()
        };
        let _ = h.vsize; // the values' extent follows from the shape; vsize is only a hint
        let values = if h.nc_type == NC_CHAR {
            // Text over all dimensions but the last (the string length).
            match shape.split_last() {
                Some((last, _)) if last.1 > 0 => Values::Text(data.chunks(last.1).map(text_of).collect()),
                Some(_) => Values::Text(vec![String::new(); count]),
                None => Values::Text(vec![text_of(&data)]),
            }
        } else {
            Values::Numbers(numbers_of(&data, h.nc_type))
        };
        let dimensions = if h.nc_type == NC_CHAR && !shape.is_empty() {
            shape[..shape.len() - 1].to_vec()
        } else {
            shape
        };
        variables.push(Variable {
            name: h.name.clone(),
            dimensions,
            values,
            attributes: h.attributes.clone(),
        });
    }
    Ok(Dataset { variables, attributes })
}

/// The `length` bytes of a variable's values at `start`, or an error naming the variable.
fn value_bytes<'a>(
    bytes: &'a [u8],
    start: usize,
    length: usize,
    origin: &Path,
    h: &VariableHeader,
) -> Result<&'a [u8]> {
    start
        .checked_add(length)
        .filter(|&end| end <= bytes.len())
        .map(|end| &bytes[start..end])
        .ok_or_else(|| {
            parse_error(
                origin,
                h.header_offset,
                format!(
                    "variable `{}`: its {length} bytes of values at offset {start} lie past the end of the file ({} bytes)",
                    super::modes::excerpt(&h.name),
                    bytes.len()
                ),
            )
        })
}

/// Writes a dataset as NetCDF3 with 64-bit offsets (`CDF\x02`, xarray's `NETCDF3_64BIT`): every
/// number as `double`, text as `char` over an added `string<N>` dimension (N the longest
/// string's bytes, at least 1) with `_Encoding = "utf-8"`, so that xarray reads strings back.
///
/// Every variable's dimensions must agree with the others' of the same name (the writer's own
/// datasets do; a conflict is a programming error and panics in debug builds only).
pub fn format_netcdf3(dataset: &Dataset) -> Vec<u8> {
    let mut dimensions: Vec<(String, usize)> = Vec::new();
    let mut add_dimension = |name: &str, length: usize| -> usize {
        if let Some(k) = dimensions.iter().position(|d| d.0 == name) {
            debug_assert_eq!(dimensions[k].1, length, "dimension {name}");
            k
        } else {
            dimensions.push((name.to_string(), length));
            dimensions.len() - 1
        }
    };
    struct Planned<'a> {
        variable: &'a Variable,
        dimension_ids: Vec<usize>,
        data: Vec<u8>,
        nc_type: u32,
        attributes: Vec<(String, Attribute)>,
    }
    let mut planned = Vec::with_capacity(dataset.variables.len());
    for variable in &dataset.variables {
        let mut dimension_ids: Vec<usize> = variable
            .dimensions
            .iter()
            .map(|(name, length)| add_dimension(name, *length))
            .collect();
        let mut attributes = variable.attributes.clone();
        let (nc_type, data) = match &variable.values {
            Values::Numbers(v) => (NC_DOUBLE, v.iter().flat_map(|x| x.to_be_bytes()).collect()),
            Values::Text(strings) => {
                let width = strings.iter().map(|s| s.len()).max().unwrap_or(0).max(1);
                dimension_ids.push(add_dimension(&format!("string{width}"), width));
                let mut data = Vec::with_capacity(width * strings.len());
                for s in strings {
                    data.extend_from_slice(s.as_bytes());
                    data.resize(data.len() + width - s.len(), 0);
                }
                if !attributes.iter().any(|a| a.0 == "_Encoding") {
                    attributes.push(("_Encoding".into(), Attribute::Text("utf-8".into())));
                }
                (NC_CHAR, data)
            }
        };
        planned.push(Planned {
            variable,
            dimension_ids,
            data,
            nc_type,
            attributes,
        });
    }

    let mut header = Vec::new();
    header.extend_from_slice(b"CDF\x02");
    put_u32(&mut header, 0); // numrecs: no record dimension
    put_list_header(&mut header, NC_DIMENSION, dimensions.len());
    for (name, length) in &dimensions {
        put_name(&mut header, name);
        put_u32(&mut header, *length as u32);
    }
    put_attributes(&mut header, &dataset.attributes);
    put_list_header(&mut header, NC_VARIABLE, planned.len());
    // The offsets are 8-byte words whatever their values, so the header's length is known once
    // the entries are laid out with placeholders; the offsets are patched in after.
    let mut begin_slots = Vec::with_capacity(planned.len());
    for p in &planned {
        put_name(&mut header, &p.variable.name);
        put_u32(&mut header, p.dimension_ids.len() as u32);
        for &id in &p.dimension_ids {
            put_u32(&mut header, id as u32);
        }
        put_attributes(&mut header, &p.attributes);
        put_u32(&mut header, p.nc_type);
        let vsize = p.data.len().div_ceil(4) * 4;
        put_u32(&mut header, u32::try_from(vsize).unwrap_or(u32::MAX));
        begin_slots.push(header.len());
        header.extend_from_slice(&0u64.to_be_bytes());
    }
    let mut begin = header.len() as u64;
    for (p, &slot) in planned.iter().zip(&begin_slots) {
        header[slot..slot + 8].copy_from_slice(&begin.to_be_bytes());
        begin += (p.data.len().div_ceil(4) * 4) as u64;
    }
    let mut out = header;
    for p in &planned {
        out.extend_from_slice(&p.data);
        out.resize(out.len().div_ceil(4) * 4, 0);
    }
    out
}

fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_be_bytes());
}

fn put_list_header(out: &mut Vec<u8>, tag: u32, n: usize) {
    if n == 0 {
        put_u32(out, 0);
        put_u32(out, 0);
    } else {
        put_u32(out, tag);
        put_u32(out, n as u32);
    }
}

fn put_name(out: &mut Vec<u8>, name: &str) {
    put_u32(out, name.len() as u32);
    out.extend_from_slice(name.as_bytes());
    out.resize(out.len().div_ceil(4) * 4, 0);
}

fn put_attributes(out: &mut Vec<u8>, attributes: &[(String, Attribute)]) {
    put_list_header(out, NC_ATTRIBUTE, attributes.len());
    for (name, value) in attributes {
        put_name(out, name);
        match value {
            Attribute::Text(text) => {
                put_u32(out, NC_CHAR);
                put_u32(out, text.len() as u32);
                out.extend_from_slice(text.as_bytes());
            }
            Attribute::Numbers(numbers) => {
                put_u32(out, NC_DOUBLE);
                put_u32(out, numbers.len() as u32);
                for x in numbers {
                    out.extend_from_slice(&x.to_be_bytes());
                }
            }
        }
        out.resize(out.len().div_ceil(4) * 4, 0);
    }
}

/// A value of a one-number variable (`rho`, `g`, `water_depth`), if present; a variable holding
/// several values is an error naming it.
pub(crate) fn scalar(dataset: &Dataset, name: &str, origin: &Path) -> Result<Option<f64>> {
    let Some(variable) = dataset.variable(name) else {
        return Ok(None);
    };
    match &variable.values {
        Values::Numbers(v) if v.len() == 1 => Ok(Some(v[0])),
        Values::Numbers(v) => Err(variable_error(
            origin,
            name,
            format!(
                "holds {} values over {:?}; owc reads one (select it first, e.g. dataset.sel({name}=…))",
                v.len(),
                variable.dimension_names()
            ),
        )),
        Values::Text(_) => Err(variable_error(origin, name, "is text, not a number".into())),
    }
}

/// Shows a number in messages.
pub(crate) fn shown(x: f64) -> Number {
    Number::significant(x, 6)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Dataset {
        Dataset {
            variables: vec![
                Variable::numbers("omega", &[("omega", 3)], vec![0.5, 1.0, 2.0]).with_text_attribute("units", "rad/s"),
                Variable::text_coordinate("radiating_dof", vec!["Surge".into(), "Heave".into()]),
                Variable::numbers(
                    "added_mass",
                    &[("omega", 3), ("radiating_dof", 2)],
                    vec![1.0, -2.5e-300, 3.0, f64::NAN, 5.0, 1e300],
                ),
                Variable::numbers("rho", &[], vec![1025.0]),
            ],
            attributes: vec![
                ("title".into(), Attribute::Text("owc test".into())),
                ("numbers".into(), Attribute::Numbers(vec![1.0, 2.0])),
            ],
        }
    }

    /// What is written is read back bit for bit (NaN included), text and attributes too.
    #[test]
    fn netcdf3_round_trip() {
        let dataset = sample();
        let bytes = format_netcdf3(&dataset);
        assert_eq!(&bytes[..4], b"CDF\x02");
        let back = parse_netcdf3(&bytes, Path::new("t.nc")).expect("own file");
        assert_eq!(back.variables.len(), 4);
        let a = back.variable("added_mass").expect("present");
        let Values::Numbers(v) = &a.values else {
            panic!("numbers")
        };
        let Values::Numbers(w) = &dataset.variables[2].values else {
            panic!("numbers")
        };
        assert!(v.iter().zip(w).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(a.dimension_names(), vec!["omega", "radiating_dof"]);
        let dofs = back.variable("radiating_dof").expect("present");
        assert_eq!(dofs.values, Values::Text(vec!["Surge".into(), "Heave".into()]));
        assert_eq!(dofs.dimensions, vec![("radiating_dof".to_string(), 2)]);
        assert_eq!(back.attributes[0], ("title".into(), Attribute::Text("owc test".into())));
        assert_eq!(scalar(&back, "rho", Path::new("t.nc")).expect("one"), Some(1025.0));
    }

    /// A truncated file or a wrong tag is an error naming the byte, never a panic.
    #[test]
    fn damaged_files_name_the_byte() {
        let bytes = format_netcdf3(&sample());
        for cut in [3, 7, 20, 60, bytes.len() - 9] {
            let e = parse_netcdf3(&bytes[..cut], Path::new("t.nc"))
                .expect_err("truncated")
                .to_string();
            assert!(e.contains("t.nc") && e.contains("byte "), "{cut}: {e}");
        }
        let mut wrong = bytes.clone();
        wrong[8] = 0x0C; // the dimension list's tag
        let e = parse_netcdf3(&wrong, Path::new("t.nc")).expect_err("tag").to_string();
        assert!(e.contains("byte 8") && e.contains("dimensions"), "{e}");
        let mut cdf5 = bytes;
        cdf5[3] = 5;
        let e = parse_netcdf3(&cdf5, Path::new("t.nc")).expect_err("cdf5").to_string();
        assert!(e.contains("CDF-5"), "{e}");
    }

    /// Record variables interleave per record; a single one has no padding (classic format).
    #[test]
    fn record_variables_are_read_per_record() {
        // Hand-built classic file: dimension t (unlimited, 2 records), two record variables
        // a (short) and b (double), so each record is a (2 bytes + 2 padding) then b (8 bytes).
        let mut f = Vec::new();
        f.extend_from_slice(b"CDF\x01");
        put_u32(&mut f, 2);
        put_list_header(&mut f, NC_DIMENSION, 1);
        put_name(&mut f, "t");
        put_u32(&mut f, 0);
        put_list_header(&mut f, NC_ATTRIBUTE, 0);
        put_list_header(&mut f, NC_VARIABLE, 2);
        let mut slots = Vec::new();
        for (name, t, vsize) in [("a", NC_SHORT, 4u32), ("b", NC_DOUBLE, 8)] {
            put_name(&mut f, name);
            put_u32(&mut f, 1);
            put_u32(&mut f, 0);
            put_list_header(&mut f, NC_ATTRIBUTE, 0);
            put_u32(&mut f, t);
            put_u32(&mut f, vsize);
            slots.push(f.len());
            put_u32(&mut f, 0);
        }
        let start = f.len() as u32;
        f[slots[0]..slots[0] + 4].copy_from_slice(&start.to_be_bytes());
        f[slots[1]..slots[1] + 4].copy_from_slice(&(start + 4).to_be_bytes());
        for r in 0..2i16 {
            f.extend_from_slice(&(r + 7).to_be_bytes());
            f.extend_from_slice(&[0, 0]);
            f.extend_from_slice(&(f64::from(r) + 0.5).to_be_bytes());
        }
        let d = parse_netcdf3(&f, Path::new("r.nc")).expect("valid");
        assert_eq!(d.variable("a").expect("a").values, Values::Numbers(vec![7.0, 8.0]));
        assert_eq!(d.variable("b").expect("b").values, Values::Numbers(vec![0.5, 1.5]));
    }
}
