//! A file's schema, documented: the Arrow schema of a table from Python (any object of the
//! Arrow PyCapsule stream interface, such as a polars DataFrame) with each column's unit and
//! meaning as its field metadata, the required columns not nullable and the file's
//! key-value metadata, handed back through the same interface for polars' Parquet writer.

use std::collections::HashMap;
use std::sync::Arc;

use arrow_array::ffi::FFI_ArrowSchema;
use arrow_array::ffi_stream::{FFI_ArrowArrayStream, RecordBatchStreamReader};
use arrow_array::RecordBatchReader;
use arrow_schema::{DataType, Field, Fields, Schema};
use pyo3::prelude::*;
use pyo3::types::PyCapsule;

use crate::errors::{argument, Res};

/// A schema for polars' `write_parquet(arrow_schema=...)` (`__arrow_c_schema__`).
#[pyclass(frozen, name = "Schema", module = "rbla_sweep._core")]
pub struct DocumentedSchema(Schema);

#[pymethods]
impl DocumentedSchema {
    /// The Arrow PyCapsule interface: the schema.
    fn __arrow_c_schema__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyCapsule>> {
        let schema = FFI_ArrowSchema::try_from(&self.0).map_err(|e| argument(format!("schema: {e}")))?;
        Ok(PyCapsule::new_with_value(py, schema, c"arrow_schema")?)
    }
}

/// The schema of `table` (an object with `__arrow_c_stream__`; its rows are not read) with
/// `columns`' (name → (unit, meaning)) as field metadata, the `required` columns not
/// nullable (writing a null there then fails), and `metadata` as the file's.
#[pyfunction]
pub fn documented_schema(
    table: &Bound<'_, PyAny>,
    columns: HashMap<String, (String, String)>,
    required: Vec<String>,
    metadata: HashMap<String, String>,
) -> Res<DocumentedSchema> {
    let capsule = table.call_method0("__arrow_c_stream__")?;
    let capsule = capsule.cast::<PyCapsule>().map_err(|_| argument("table: __arrow_c_stream__ gave no capsule"))?;
    let stream = capsule.pointer_checked(Some(c"arrow_array_stream"))?.cast::<FFI_ArrowArrayStream>();
    // SAFETY: a capsule named "arrow_array_stream" holds an FFI_ArrowArrayStream (the
    // PyCapsule interface); from_raw moves it out and leaves a released one behind, which
    // the capsule's destructor then passes over
    let reader = unsafe { RecordBatchStreamReader::from_raw(stream.as_ptr()) }.map_err(|e| argument(format!("table: {e}")))?;
    let fields: Vec<Field> = reader
        .schema()
        .fields()
        .iter()
        .map(|f| {
            let mut f = f.as_ref().clone().with_data_type(compatible(f.data_type()));
            if required.contains(f.name()) {
                f = f.with_nullable(false);
            }
            if let Some((unit, meaning)) = columns.get(f.name()) {
                f = f.with_metadata(HashMap::from([("unit".to_string(), unit.clone()), ("meaning".to_string(), meaning.clone())]));
            }
            f
        })
        .collect();
    Ok(DocumentedSchema(Schema::new_with_metadata(fields, metadata)))
}

/// A type as pyarrow's `DataFrame.to_arrow()` gave it before (the files' Arrow schema
/// unchanged): polars exports strings as views, which the Parquet file stores the same way
/// but names otherwise in its Arrow schema; `large_string` it is, inside structs and lists too.
fn compatible(t: &DataType) -> DataType {
    let field = |f: &Arc<Field>| Arc::new(f.as_ref().clone().with_data_type(compatible(f.data_type())));
    match t {
        DataType::Utf8View => DataType::LargeUtf8,
        DataType::BinaryView => DataType::LargeBinary,
        DataType::Struct(fields) => DataType::Struct(fields.iter().map(field).collect::<Fields>()),
        DataType::List(f) => DataType::List(field(f)),
        DataType::LargeList(f) => DataType::LargeList(field(f)),
        DataType::FixedSizeList(f, n) => DataType::FixedSizeList(field(f), *n),
        other => other.clone(),
    }
}
