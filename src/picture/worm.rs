//! A worm at one instant: its points, spikes and links (actuators), or a
//! strain-wave worm's continuous body; its centre of mass; and the
//! theory's ghost worm lifted above it. The resting/sliding mode is seen
//! at a glance: green resting, orange sliding.

use super::ground::Reach;
use super::{Colour, GHOST, LONG, Pen, RELAXED, RESTING, SHORT, SLIDING, V2, ViewGround, WHITE};
use crate::control::Cycle;
use crate::gait::Gait;
use crate::scene::PatchSpec;

/// Height of the theory's ghost worm above the simulated one, in view units.
const GHOST_LIFT: f32 = 0.45;
/// Vertical distance between the lanes of several worms, in view units.
pub const LANE: f32 = 1.2;

/// How a point meets the ground at an instant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Foot {
    /// No spike, nothing to rest on.
    Free,
    /// Its spike holds it.
    Resting,
    /// It slides.
    Sliding,
}

/// One worm at one instant, as the drawing needs it.
pub struct WormLook<'a> {
    /// Its place in the scene: worm i is drawn in lane i, below worm 0.
    pub index: usize,
    /// Its gait (a strain wave is drawn as one body).
    pub gait: &'a Gait,
    /// Its links' rest length l0.
    pub rest_length: f64,
    /// Positions along the ground, head first.
    pub positions: &'a [f64],
    /// How each point meets the ground.
    pub feet: &'a [Foot],
    /// Height of the points' centres above the ground.
    pub height: f64,
    /// The theory's positions, head first.
    pub theory: &'a [f64],
    /// The controller's cycles begun so far (none without a controller).
    pub cycles: &'a [Cycle],
}

/// The length the drawing scales with: a link's rest length, or for a
/// strain-wave worm of many cells a seventh of its body, so that any body
/// fills the view as a seven-point worm does.
pub fn view_unit(gait: &Gait, rest_length: f64) -> f32 {
    match gait {
        Gait::Soliton(wave) => (wave.body_length() / 7.0) as f32,
        _ => rest_length as f32,
    }
}

impl WormLook<'_> {
    /// The drawing's length unit for this worm ([`view_unit`]).
    pub fn unit(&self) -> f32 {
        view_unit(self.gait, self.rest_length)
    }

    /// Height of its lane's ground line: worm i is drawn i lanes below.
    pub fn lane(&self) -> f32 {
        -(self.index as f32) * LANE * self.unit()
    }

    /// Centre of mass along the ground (equal masses).
    pub fn centre_of_mass(&self) -> f64 {
        self.positions.iter().sum::<f64>() / self.positions.len() as f64
    }

    /// Where its points and its ghost's lie in the plane.
    pub fn outline<'a>(&'a self, ground: &'a ViewGround) -> impl Iterator<Item = V2> + 'a {
        let height = self.height as f32 + self.lane();
        let lift = height + GHOST_LIFT * self.unit();
        let points = self
            .positions
            .iter()
            .map(move |&x| ground.at(x as f32, height));
        points.chain((self.theory.iter()).map(move |&x| ground.at(x as f32, lift)))
    }

    /// The worm on its lane of `ground`: the ground line `reach` either
    /// side of `centre` (positions along it, in rest lengths) with
    /// `patches`, the controller's marks, the body and spikes, the centre
    /// of mass and the ghost.
    pub fn draw(
        &self,
        pen: &mut impl Pen,
        ground: &ViewGround,
        patches: &[PatchSpec],
        (centre, reach): (f32, f32),
    ) {
        let (l0, lane) = (self.unit(), self.lane());
        let reach = Reach {
            centre,
            reach: reach * l0,
            l0,
        };
        ground.draw(pen, patches, lane, reach);
        ground.draw_cycles(pen, self.cycles, lane, l0);
        let cell = self.rest_length as f32;
        let radius = 0.07 * l0.min(3.0 * cell);
        let body = Body {
            height: self.height as f32 + lane,
            lane,
            ground,
            l0,
            cell,
        };
        match self.gait {
            Gait::Soliton(wave) => body.continuous(pen, self.positions, wave.amplitude),
            _ => body.actuators(pen, self.positions, radius, self.feet),
        }
        for (&x, &foot) in self.positions.iter().zip(self.feet) {
            if foot != Foot::Free {
                body.spike(pen, x as f32, radius, foot == Foot::Resting);
            }
        }
        let centre_of_mass = ground.at(self.centre_of_mass() as f32, body.height);
        pen.cross(centre_of_mass, 0.15 * l0, WHITE);
        body.ghost(pen, self.theory, radius);
    }
}

/// Where one worm is drawn: its points' height, its lane's ground line,
/// the terrain, the drawing's length unit and the worm's rest length.
struct Body<'a> {
    height: f32,
    lane: f32,
    ground: &'a ViewGround,
    l0: f32,
    cell: f32,
}

impl Body<'_> {
    fn at(&self, x: f32, y: f32) -> V2 {
        self.ground.at(x, y)
    }

    /// Points as circles (green resting, orange sliding) and links as actuators.
    fn actuators(&self, pen: &mut impl Pen, x: &[f64], radius: f32, feet: &[Foot]) {
        for pair in x.windows(2) {
            let (a, b) = (pair[0] as f32, pair[1] as f32);
            // Blue when contracted, red when extended (±10 % of l0 spans the scale).
            let stretch = ((a - b) / self.l0 - 1.0) * 5.0;
            let colour = SHORT.mix(LONG, (0.5 + stretch).clamp(0.0, 1.0));
            let (rear, front) = (self.at(b, self.height), self.at(a, self.height));
            actuator(pen, rear, front, radius, colour);
        }
        for (&x, &foot) in x.iter().zip(feet) {
            let colour = if foot == Foot::Resting {
                RESTING
            } else {
                SLIDING
            };
            pen.circle(self.at(x as f32, self.height), radius, colour);
        }
    }

    /// The body as one band: cell i spans the midpoints to its neighbours
    /// (half a link beyond the end centres), its strain ε = length/r − 1
    /// colours it from blue (contracted by |ε̂|) to red (extended by |ε̂|),
    /// and its thickness is inversely proportional to its length: a cell
    /// keeps its area, as a fluid-filled segment keeps its volume.
    fn continuous(&self, pen: &mut impl Pen, x: &[f64], amplitude: f64) {
        let n = x.len();
        let x = |i: usize| x[i] as f32;
        let edge = |i: usize| match i {
            0 => x(0) + 0.5 * (x(0) - x(1)),
            _ if i == n => x(n - 1) - 0.5 * (x(n - 2) - x(n - 1)),
            _ => 0.5 * (x(i - 1) + x(i)),
        };
        let thickness = 0.25 * self.l0;
        let scale = amplitude.abs().max(1e-3) as f32;
        let (mut top, mut bottom) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
        for i in 0..n {
            let (front, rear) = (edge(i), edge(i + 1));
            let length = (front - rear).max(1e-6 * self.cell);
            let strain = length / self.cell - 1.0;
            let colour = strain_colour((strain / scale).clamp(-1.0, 1.0));
            let half = 0.5 * thickness * self.cell / length;
            let (y0, y1) = (
                self.height + 0.2 * thickness - half,
                self.height + 0.2 * thickness + half,
            );
            // Fill the cell with vertical strokes: three, or more for long cells.
            let strokes = 3.max((40.0 * length / self.l0) as usize);
            for k in 0..=strokes {
                let xs = rear + (front - rear) * k as f32 / strokes as f32;
                pen.line(self.at(xs, y0), self.at(xs, y1), colour);
            }
            top.push(self.at(front, y1));
            bottom.push(self.at(front, y0));
            if i + 1 == n {
                top.push(self.at(rear, y1));
                bottom.push(self.at(rear, y0));
            }
        }
        pen.strip(top, WHITE);
        pen.strip(bottom, WHITE);
    }

    /// A spike: a barb pointing backward, the way it digs in, green while it rests.
    fn spike(&self, pen: &mut impl Pen, x: f32, radius: f32, resting: bool) {
        let colour = if resting { RESTING } else { SLIDING };
        let size = self.l0.min(3.0 * self.cell);
        let tip = self.at(x - 0.12 * size, self.lane);
        pen.line(self.at(x, self.height - radius), tip, colour);
        pen.line(tip, self.at(x + 0.02 * size, self.lane), colour);
    }

    /// The theory's ghost worm, lifted above the simulated one.
    fn ghost(&self, pen: &mut impl Pen, ghost: &[f64], radius: f32) {
        let lift = self.height + GHOST_LIFT * self.l0;
        pen.strip(ghost.iter().map(|&x| self.at(x as f32, lift)), GHOST);
        for &x in ghost {
            pen.circle(self.at(x as f32, lift), 0.6 * radius, GHOST);
        }
        let centre = ghost.iter().sum::<f64>() as f32 / ghost.len() as f32;
        pen.cross(self.at(centre, lift), 0.1 * self.l0, GHOST);
    }
}

/// Blue at full contraction (−1), grey at rest (0), red at full extension (+1).
fn strain_colour(relative: f32) -> Colour {
    if relative < 0.0 {
        RELAXED.mix(SHORT, -relative)
    } else {
        RELAXED.mix(LONG, relative)
    }
}

/// A link drawn as an actuator: rods from both points and a sleeve whose
/// overlap shows the length change.
fn actuator(pen: &mut impl Pen, rear: V2, front: V2, radius: f32, colour: Colour) {
    let along = (front - rear).try_normalize(0.0).unwrap_or_else(V2::zeros);
    let across = V2::new(-along.y, along.x) * radius * 0.6;
    let (a, b) = (rear + along * radius, front - along * radius);
    let mid = 0.5 * (a + b);
    let sleeve = 0.25 * (b - a).norm();
    pen.line(a, b, colour);
    let (s0, s1) = (mid - along * sleeve, mid + along * sleeve);
    pen.strip(
        [
            s0 + across,
            s1 + across,
            s1 - across,
            s0 - across,
            s0 + across,
        ],
        colour,
    );
}
