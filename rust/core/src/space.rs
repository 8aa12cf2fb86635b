//! Design spaces addressed by index, one spring type each, behind one [`Space`] trait:
//! full-factorial grids (mixed radix, here), space-filling samples (the `sample` module)
//! and explicit lists of designs ([`Points`], what an optimiser asks for); [`Typed`]
//! puts the spaces of several types one after the other.
//!
//! A design is never materialised outside the chunk being evaluated: an index decodes to
//! its [`Params`] when it is evaluated.

use crate::error::{Error, Result};
use crate::material::MATERIALS;
use crate::params::{parameter_index, Params};
use crate::spring::SpringType;

/// Most dimensions of one spring type's space.
pub const MAX_DIMS: usize = 10;

/// Checks one value of a dimension: a material index, a whole number of springs ≥ 1, or a
/// finite positive quantity; the error says which.
pub fn check_level(name: &str, x: f64) -> Result<()> {
    let (ok, need) = match name {
        "material" => (x >= 0.0 && (x as usize) < MATERIALS.len() && x.fract() == 0.0, "a material index"),
        "n_springs" => (x >= 1.0 && x.fract() == 0.0 && x <= u32::MAX as f64, "a whole number >= 1"),
        _ => (x.is_finite() && x > 0.0, "a finite number > 0"),
    };
    if ok {
        Ok(())
    } else {
        Err(Error::arg(name, x, &format!("must be {need}")))
    }
}

/// The dimension names of one type's space, checked against the number given.
fn type_dimensions(t: SpringType, given: usize, what: &str) -> Result<Vec<&'static str>> {
    let names = t.parameters();
    if names.len() != given {
        let msg = format!(
            "{} takes one {what} per parameter ({})",
            t.name(),
            names.join(", ")
        );
        return Err(Error::arg("spring_type", t.name(), &msg));
    }
    Ok(names)
}

/// One spring type's design space addressed by index: a grid (mixed radix) or a sample
/// (a sequence), over that type's [`SpringType::parameters`].
pub trait Space: Sync {
    /// Number of designs.
    fn size(&self) -> Result<u64>;
    /// The value of each dimension for design `index`, written to `out[..dims]`.
    fn decode(&self, index: u64, out: &mut [f64; MAX_DIMS]);
}

/// Levels of each dimension of one type (material as an index into [`MATERIALS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub levels: Vec<Vec<f64>>,
}

impl Grid {
    pub fn new(t: SpringType, levels: Vec<Vec<f64>>) -> Result<Self> {
        let names = type_dimensions(t, levels.len(), "level list")?;
        for (name, lv) in names.iter().zip(&levels) {
            if lv.is_empty() {
                return Err(Error::arg(name, "[]", "needs at least one level"));
            }
            for &x in lv {
                check_level(name, x)?;
            }
        }
        let g = Grid { levels };
        g.size()?;
        Ok(g)
    }
}

impl Space for Grid {
    /// Number of designs, the product of the level counts.
    fn size(&self) -> Result<u64> {
        self.levels.iter().try_fold(1u64, |acc, l| {
            acc.checked_mul(l.len() as u64)
                .ok_or_else(|| Error::arg("grid", "overflow", "more than 2^64 designs"))
        })
    }

    /// Mixed-radix decode of a design index into one level per dimension.
    fn decode(&self, mut index: u64, out: &mut [f64; MAX_DIMS]) {
        for d in (0..self.levels.len()).rev() {
            let n = self.levels[d].len() as u64;
            out[d] = self.levels[d][(index % n) as usize];
            index /= n;
        }
    }
}

/// A design space of several spring types: each type's own space, indexed one after the
/// other in the order given (design ids `start..start + size` of each part).
pub struct Typed<S> {
    parts: Vec<(SpringType, S)>,
    /// index of the first design of each part, then the total
    starts: Vec<u64>,
    /// per part: where each of its dimensions goes in [`crate::params::PARAMETERS`]
    slots: Vec<Vec<usize>>,
}

impl<S: Space> Typed<S> {
    pub fn new(parts: Vec<(SpringType, S)>) -> Result<Self> {
        if parts.is_empty() {
            return Err(Error::arg(
                "spring_type",
                "[]",
                "needs at least one spring type",
            ));
        }
        let mut starts = vec![0u64];
        for (i, (t, space)) in parts.iter().enumerate() {
            if parts[..i].iter().any(|(u, _)| u == t) {
                return Err(Error::arg("spring_type", t.name(), "given twice"));
            }
            let total = starts[i]
                .checked_add(space.size()?)
                .ok_or_else(|| Error::arg("grid", "overflow", "more than 2^64 designs"))?;
            starts.push(total);
        }
        let slots = parts
            .iter()
            .map(|(t, _)| {
                t.parameters()
                    .iter()
                    .map(|p| parameter_index(p).expect("a type's parameters are in PARAMETERS"))
                    .collect()
            })
            .collect();
        Ok(Typed {
            parts,
            starts,
            slots,
        })
    }

    pub fn size(&self) -> u64 {
        self.starts[self.parts.len()]
    }

    /// Each part's type and design count.
    pub fn sizes(&self) -> Vec<(SpringType, u64)> {
        self.parts
            .iter()
            .enumerate()
            .map(|(i, (t, _))| (*t, self.starts[i + 1] - self.starts[i]))
            .collect()
    }

    /// The type of design `index` and its parameters (NaN where its type has none).
    pub fn point(&self, index: u64) -> (SpringType, Params) {
        let part = self.starts.partition_point(|&s| s <= index) - 1;
        let (t, space) = &self.parts[part];
        let mut local = [0.0; MAX_DIMS];
        space.decode(index - self.starts[part], &mut local);
        let mut p = Params::UNSET.values();
        for (&slot, &x) in self.slots[part].iter().zip(&local) {
            p[slot] = x;
        }
        (*t, Params::from_values(&p))
    }
}

/// An explicit list of designs of one type, each given by its type's parameters in
/// [`SpringType::parameters`] order (material as an index into [`MATERIALS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Points {
    rows: Vec<[f64; MAX_DIMS]>,
}

impl Points {
    /// Checks every value of every design against its dimension's domain; the error names
    /// the design and the parameter.
    pub fn new(t: SpringType, designs: &[Vec<f64>]) -> Result<Self> {
        let names = t.parameters();
        let rows = designs
            .iter()
            .enumerate()
            .map(|(i, d)| {
                if d.len() != names.len() {
                    let why = format!("a {} design has {} parameters ({})", t.name(), names.len(), names.join(", "));
                    return Err(Error::arg(&format!("designs[{i}]"), d.len(), &why));
                }
                let mut row = [f64::NAN; MAX_DIMS];
                for (j, (name, &x)) in names.iter().zip(d).enumerate() {
                    check_level(name, x).map_err(|e| e.renamed(&format!("designs[{i}].{name}")))?;
                    row[j] = x;
                }
                Ok(row)
            })
            .collect::<Result<_>>()?;
        Ok(Points { rows })
    }
}

impl Space for Points {
    fn size(&self) -> Result<u64> {
        Ok(self.rows.len() as u64)
    }

    fn decode(&self, index: u64, out: &mut [f64; MAX_DIMS]) {
        *out = self.rows[index as usize];
    }
}
