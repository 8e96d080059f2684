//! Step 5 of the plan, the trim: the prediction errs on the safe side, so each rung's rates
//! are then made coarser one rate class at a time, by measurement alone.

use super::{RatePlanner, Step};
use crate::error::Result;
use crate::geometry::adaptive::teapot_adaptive;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::{vertex_normals, Weighting};
use crate::measure::adaptive_rates::{measure_mesh, rung_deg};

/// Errors this large or larger are not allowed in a trimmed mesh: the shading there faces away.
const TURNED_DEG: f64 = 90.0;

/// The triangles of `mesh` that are folded (turned more than 90° from the surface at their
/// centroid) or touch a vertex whose `weighting` normal is turned more than 90° from the exact
/// normal there: the p95 allows both, a reader sees them.
pub(super) fn turned_triangles(mesh: &Mesh, weighting: Weighting) -> Vec<usize> {
    let Some(exact) = &mesh.true_normals else {
        return Vec::new();
    };
    let (normals, _) = vertex_normals(mesh, weighting);
    let turned = |v: u32| normals[v as usize].dot(exact[v as usize]) < 0.0;
    let mut bad = mesh.folded_triangles();
    bad.extend((0..mesh.triangles.len()).filter(|&t| mesh.triangles[t].iter().any(|&v| turned(v))));
    bad.sort_unstable();
    bad.dedup();
    bad
}

/// One rate class made one rate coarser.
struct Move {
    /// Triangles saved per degree the p95 grows: measured, or a bound from an earlier step.
    per_degree: f64,
    /// The class.
    class: usize,
    /// The step and its triangles, if measured on the current step.
    on_current: Option<(Step, usize)>,
}

impl Move {
    /// A move not measured yet: it goes first.
    fn unmeasured(class: usize) -> Move {
        Move {
            per_degree: f64::INFINITY,
            class,
            on_current: None,
        }
    }
}

impl RatePlanner {
    /// `step` (rung `j`) with classes made one rate coarser while the mesh, measured, still
    /// meets the rung with nothing turned over and no pixel off by 90° or more; none goes below
    /// `floor`. Each move taken is the one that saves the most triangles per degree the p95
    /// grows. Lazily: a move's figure measured before the last move was taken stands for an
    /// upper bound (later moves only add error), so only the move on top is measured again.
    /// A class whose move fails is not tried again. What it saves, and the variants tried, are
    /// in the book's performance notes.
    // ANCHOR: trim_round
    pub(super) fn trim(&self, mut step: Step, j: usize, floor: &[usize]) -> Result<Step> {
        let budget = rung_deg(j);
        let mut triangles = teapot_adaptive(&step.rates)?.triangles.len();
        let mut moves: Vec<Move> = (0..step.classes.len())
            .filter(|&c| step.classes[c] > floor[c])
            .map(Move::unmeasured)
            .collect();
        loop {
            moves.sort_by(|a, b| {
                (b.per_degree.total_cmp(&a.per_degree)).then(a.class.cmp(&b.class))
            });
            if moves.is_empty() {
                return Ok(step);
            }
            let Move {
                class, on_current, ..
            } = moves.remove(0);
            if let Some((trial, fewer)) = on_current {
                (step, triangles) = (trial, fewer);
                moves.iter_mut().for_each(|m| m.on_current = None);
                if step.classes[class] > floor[class] {
                    moves.push(Move::unmeasured(class));
                }
                continue;
            }
            step.tries += 1;
            if let Some((trial, fewer)) = self.coarser(&step, class, budget, triangles)? {
                let grown = (trial.measured.p95_deg - step.measured.p95_deg).max(1e-9);
                let tries = step.tries;
                moves.push(Move {
                    per_degree: (triangles - fewer) as f64 / grown,
                    class,
                    on_current: Some((Step { tries, ..trial }, fewer)),
                });
            }
        }
    }
    // ANCHOR_END: trim_round

    /// `step` with class `c` one rate coarser and its triangles, if that has fewer than
    /// `triangles` and the measured mesh meets `budget` with nothing turned over.
    fn coarser(
        &self,
        step: &Step,
        c: usize,
        budget: f64,
        triangles: usize,
    ) -> Result<Option<(Step, usize)>> {
        let mut classes = step.classes.clone();
        classes[c] -= 1;
        let rates = self.classes.rates(&classes);
        let mesh = teapot_adaptive(&rates)?;
        let fewer = mesh.triangles.len();
        if fewer >= triangles || !turned_triangles(&mesh, self.weighting).is_empty() {
            return Ok(None);
        }
        let measured = measure_mesh(mesh, &self.view, self.weighting);
        if measured.p95_deg > budget || measured.max_deg >= TURNED_DEG {
            return Ok(None);
        }
        let trial = Step {
            rates,
            classes,
            measured,
            ..step.clone()
        };
        Ok(Some((trial, fewer)))
    }
}
