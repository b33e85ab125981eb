//! CSV from a library's `Serialize` records: a column per field, in the order the record
//! declares them (a flattened map's entries included), so a report's columns are written
//! where its fields are defined and never listed again here. Cells as [`csv_field`] and
//! [`csv_number`] write them; `None` is an empty cell.

use crate::output::{csv_field, csv_number};
use serde::ser::{self, Impossible, Serialize};
use std::fmt::Display;

/// Why a record cannot be a CSV row: a field that is not a single cell.
#[derive(Debug)]
pub struct CsvError(String);

impl Display for CsvError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write a CSV row: {}", self.0)
    }
}

impl std::error::Error for CsvError {}

impl ser::Error for CsvError {
    fn custom<T: Display>(msg: T) -> Self {
        CsvError(msg.to_string())
    }
}

/// The methods of a serializer for what it does not take: each returns `$err()`.
macro_rules! refuse {
    ($err:ident; $($m:ident)*) => { $(refuse!(@ $err $m);)* };
    (@ $err:ident bool) => { fn serialize_bool(self, _: bool) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident i8) => { fn serialize_i8(self, _: i8) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident i16) => { fn serialize_i16(self, _: i16) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident i32) => { fn serialize_i32(self, _: i32) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident i64) => { fn serialize_i64(self, _: i64) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident u8) => { fn serialize_u8(self, _: u8) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident u16) => { fn serialize_u16(self, _: u16) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident u32) => { fn serialize_u32(self, _: u32) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident u64) => { fn serialize_u64(self, _: u64) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident f32) => { fn serialize_f32(self, _: f32) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident f64) => { fn serialize_f64(self, _: f64) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident char) => { fn serialize_char(self, _: char) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident str) => { fn serialize_str(self, _: &str) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident bytes) => { fn serialize_bytes(self, _: &[u8]) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident none) => { fn serialize_none(self) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident some) => {
        fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<Self::Ok, CsvError> { Err($err()) }
    };
    (@ $err:ident unit) => { fn serialize_unit(self) -> Result<Self::Ok, CsvError> { Err($err()) } };
    (@ $err:ident unit_struct) => {
        fn serialize_unit_struct(self, _: &'static str) -> Result<Self::Ok, CsvError> { Err($err()) }
    };
    (@ $err:ident unit_variant) => {
        fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<Self::Ok, CsvError> { Err($err()) }
    };
    (@ $err:ident newtype_variant) => {
        fn serialize_newtype_variant<T: Serialize + ?Sized>(self, _: &'static str, _: u32, _: &'static str, _: &T) -> Result<Self::Ok, CsvError> { Err($err()) }
    };
    (@ $err:ident seq) => {
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, CsvError> { Err($err()) }
    };
    (@ $err:ident tuple) => {
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, CsvError> { Err($err()) }
    };
    (@ $err:ident tuple_struct) => {
        fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, CsvError> { Err($err()) }
    };
    (@ $err:ident tuple_variant) => {
        fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeTupleVariant, CsvError> { Err($err()) }
    };
    (@ $err:ident map) => {
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, CsvError> { Err($err()) }
    };
    (@ $err:ident struct) => {
        fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, CsvError> { Err($err()) }
    };
    (@ $err:ident struct_variant) => {
        fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeStructVariant, CsvError> { Err($err()) }
    };
}

/// The header (the first record's field names) and one line per record; nothing for no
/// record.
pub fn to_csv<T: Serialize>(records: &[T]) -> Result<String, CsvError> {
    let mut out = String::new();
    for (i, record) in records.iter().enumerate() {
        let mut row = Row::default();
        record.serialize(&mut row)?;
        if i == 0 {
            out += &row.header.join(",");
            out.push('\n');
        }
        out += &row.cells.join(",");
        out.push('\n');
    }
    Ok(out)
}

/// A record being written: its column names and cells.
#[derive(Default)]
struct Row {
    header: Vec<String>,
    cells: Vec<String>,
}

impl Row {
    /// A column: its name as a header cell (quoted when it must be), and its value.
    fn push(&mut self, name: String, value: &(impl Serialize + ?Sized)) -> Result<(), CsvError> {
        self.header.push(name);
        self.cells.push(value.serialize(Cell)?);
        Ok(())
    }
}

fn not_a_record() -> CsvError {
    CsvError("a record is a struct or a map of cells".into())
}

/// Serializes a record (a struct, or a map as a flattened struct becomes) into a [`Row`].
impl<'a> ser::Serializer for &'a mut Row {
    type Ok = ();
    type Error = CsvError;
    type SerializeSeq = Impossible<(), CsvError>;
    type SerializeTuple = Impossible<(), CsvError>;
    type SerializeTupleStruct = Impossible<(), CsvError>;
    type SerializeTupleVariant = Impossible<(), CsvError>;
    type SerializeMap = RowMap<'a>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), CsvError>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, CsvError> {
        Ok(self)
    }

    fn serialize_map(self, _: Option<usize>) -> Result<RowMap<'a>, CsvError> {
        Ok(RowMap {
            row: self,
            key: None,
        })
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        value.serialize(self)
    }

    refuse! { not_a_record;
        bool i8 i16 i32 i64 u8 u16 u32 u64 f32 f64 char str bytes none some unit
        unit_struct unit_variant newtype_variant seq tuple tuple_struct tuple_variant
        struct_variant
    }
}

impl ser::SerializeStruct for &mut Row {
    type Ok = ();
    type Error = CsvError;

    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), CsvError> {
        self.push(csv_field(key), value)
    }

    fn end(self) -> Result<(), CsvError> {
        Ok(())
    }
}

/// A record written as a map: keys are column names (written as cells, so quoted).
struct RowMap<'a> {
    row: &'a mut Row,
    key: Option<String>,
}

impl ser::SerializeMap for RowMap<'_> {
    type Ok = ();
    type Error = CsvError;

    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), CsvError> {
        self.key = Some(key.serialize(Cell)?);
        Ok(())
    }

    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CsvError> {
        let key = self
            .key
            .take()
            .ok_or_else(|| CsvError("a value without a key".into()))?;
        self.row.push(key, value)
    }

    fn end(self) -> Result<(), CsvError> {
        Ok(())
    }
}

/// Serializes one cell to its text: numbers as [`csv_number`] (integers exactly), text
/// quoted when it must be, `None` empty.
struct Cell;

fn not_a_cell() -> CsvError {
    CsvError("a field is a number, a bool, a text or an option of one".into())
}

macro_rules! integer_cells {
    ($($method:ident $ty:ty),*) => {
        $(fn $method(self, v: $ty) -> Result<String, CsvError> {
            Ok(v.to_string())
        })*
    };
}

impl ser::Serializer for Cell {
    type Ok = String;
    type Error = CsvError;
    type SerializeSeq = Impossible<String, CsvError>;
    type SerializeTuple = Impossible<String, CsvError>;
    type SerializeTupleStruct = Impossible<String, CsvError>;
    type SerializeTupleVariant = Impossible<String, CsvError>;
    type SerializeMap = Impossible<String, CsvError>;
    type SerializeStruct = Impossible<String, CsvError>;
    type SerializeStructVariant = Impossible<String, CsvError>;

    integer_cells!(serialize_i8 i8, serialize_i16 i16, serialize_i32 i32, serialize_i64 i64,
        serialize_u8 u8, serialize_u16 u16, serialize_u32 u32, serialize_u64 u64,
        serialize_bool bool);

    fn serialize_f32(self, v: f32) -> Result<String, CsvError> {
        Ok(csv_number(f64::from(v)))
    }
    fn serialize_f64(self, v: f64) -> Result<String, CsvError> {
        Ok(csv_number(v))
    }
    fn serialize_char(self, v: char) -> Result<String, CsvError> {
        Ok(csv_field(&v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<String, CsvError> {
        Ok(csv_field(v))
    }
    fn serialize_none(self) -> Result<String, CsvError> {
        Ok(String::new())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<String, CsvError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<String, CsvError> {
        Ok(String::new())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<String, CsvError> {
        Ok(csv_field(variant))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<String, CsvError> {
        v.serialize(self)
    }

    refuse! { not_a_cell;
        bytes unit_struct newtype_variant seq tuple tuple_struct tuple_variant map struct
        struct_variant
    }
}
