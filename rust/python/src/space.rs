//! A run's design space, parsed once: a grid, a sample or given designs, of one or more
//! spring types, whose chunks come out as the run's table.

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;

use rbla_core::sample::{Method, Sample};
use rbla_core::space::{Grid, Points, Space, Typed};
use rbla_core::sweep::Ids;

use crate::convert::{sample_range, spring_type};
use crate::errors::Res;
use crate::sweep::{evaluated, Context};
use crate::table::{table, Table};

enum Kind {
    Grid(Typed<Grid>),
    Sample(Typed<Sample>),
    Points(Typed<Points>),
}

/// A design space of one part per spring type, built once per run and reused by every
/// chunk: `DesignSpace.grid`, `DesignSpace.sample` or `DesignSpace.designs`.
#[pyclass(frozen, name = "DesignSpace", module = "rbla_sweep._core")]
pub struct DesignSpace(Kind);

/// Given designs: one (spring type, designs matrix) part per type, each row a design's
/// parameters in its type's order (material as an index into the material table),
/// design_id numbering the designs in the order given.
pub fn points(parts: Vec<(String, PyReadonlyArray2<'_, f64>)>) -> Res<Typed<Points>> {
    let parts = parts
        .into_iter()
        .map(|(t, designs)| {
            let t = spring_type(&t)?;
            let rows: Vec<Vec<f64>> = designs.as_array().rows().into_iter().map(|r| r.to_vec()).collect();
            Ok((t, Points::new(t, &rows)?))
        })
        .collect::<Res<Vec<_>>>()?;
    Ok(Typed::new(parts)?)
}

/// Evaluates designs of a space as the run's table (only the `columns` named, if given).
fn chunk_table<S: Space>(
    py: Python<'_>,
    space: &Typed<S>,
    ctx: &Context,
    ids: Ids<'_>,
    columns: Option<Vec<String>>,
    feasible_only: bool,
) -> Res<Table> {
    let chunk = evaluated(py, space, ctx, ids, columns.as_deref(), false, feasible_only)?;
    // built with the GIL released too, while the run's thread tallies the previous chunk
    py.detach(|| table(chunk, &ctx.0.cycle_names(), ctx.0.model, columns.as_deref()))
}

#[pymethods]
impl DesignSpace {
    /// A grid: one (spring type, level lists) part per type, level lists in the type's
    /// parameter order.
    #[staticmethod]
    fn grid(parts: Vec<(String, Vec<Vec<f64>>)>) -> Res<Self> {
        let parts = parts
            .into_iter()
            .map(|(t, levels)| {
                let t = spring_type(&t)?;
                Ok((t, Grid::new(t, levels)?))
            })
            .collect::<Res<Vec<_>>>()?;
        Ok(DesignSpace(Kind::Grid(Typed::new(parts)?)))
    }

    /// A sample: one (spring type, designs, ranges) part per type, ranges in the type's
    /// parameter order; `method` "sobol", "lhs" or "random".
    #[staticmethod]
    fn sample(parts: Vec<(String, u64, Vec<Bound<'_, PyAny>>)>, method: &str, seed: u32) -> Res<Self> {
        let method: Method = method.parse()?;
        let parts = parts
            .into_iter()
            .map(|(t, n, ranges)| {
                let t = spring_type(&t)?;
                let names = t.parameters();
                let ranges = names.iter().zip(&ranges).map(|(d, r)| sample_range(d, r)).collect::<Res<Vec<_>>>()?;
                Ok((t, Sample::new(t, ranges, n, method, seed)?))
            })
            .collect::<Res<Vec<_>>>()?;
        Ok(DesignSpace(Kind::Sample(Typed::new(parts)?)))
    }

    /// Given designs (see [`points`]).
    #[staticmethod]
    fn designs(parts: Vec<(String, PyReadonlyArray2<'_, f64>)>) -> Res<Self> {
        Ok(DesignSpace(Kind::Points(points(parts)?)))
    }

    /// How many designs each part holds, in the order given.
    #[getter]
    fn sizes(&self) -> Vec<u64> {
        let sizes = match &self.0 {
            Kind::Grid(s) => s.sizes(),
            Kind::Sample(s) => s.sizes(),
            Kind::Points(s) => s.sizes(),
        };
        sizes.into_iter().map(|(_, n)| n).collect()
    }

    /// Designs start..end (every design by default) as the run's table. `columns`: only
    /// these output columns (and the mechanism's); `ids`: these designs instead of
    /// start..end; `feasible_only`: the drive cycles run for the feasible designs only, the
    /// others' outcome columns NaN and their engagements 0 (for a run that keeps no
    /// infeasible row).
    #[pyo3(signature = (context, start=0, end=None, *, columns=None, ids=None, feasible_only=false))]
    #[allow(clippy::too_many_arguments)]
    fn chunk(
        &self,
        py: Python<'_>,
        context: &Context,
        start: u64,
        end: Option<u64>,
        columns: Option<Vec<String>>,
        ids: Option<Vec<u64>>,
        feasible_only: bool,
    ) -> Res<Table> {
        let end = end.unwrap_or_else(|| self.sizes().iter().sum());
        let which = ids.as_deref().map_or(Ids::Range(start, end), Ids::List);
        match &self.0 {
            Kind::Grid(s) => chunk_table(py, s, context, which, columns, feasible_only),
            Kind::Sample(s) => chunk_table(py, s, context, which, columns, feasible_only),
            Kind::Points(s) => chunk_table(py, s, context, which, columns, feasible_only),
        }
    }
}
