//! Where each frame looks. The scale is fixed for the film: the app's
//! view width across the frame, or more if the first worm (with its ghost)
//! would not fit in half the frame somewhere on its way (steep ground), or
//! if the lanes of several worms need the height. Unlike the app's camera,
//! which glides after the worm, the film's stands still while the first
//! worm's centre of mass stays in the middle two fifths of the frame, then
//! moves on by two fifths of a frame: the terrain stays put under the worm, so its motion
//! is seen against the ground, and a GIF stores only what moved.

use super::cast::Cast;
use crate::picture::{LANE, V2, VIEW_WIDTH, ViewGround, WormLook};
use crate::report::Recorder;

/// How far from the frame's centre, in frames, the first worm's centre of
/// mass may go before the frame moves on (by twice as far).
const BAND: f32 = 0.2;

/// A film's fixed scale and its ground.
pub struct Camera {
    /// The terrain as the drawing maps it.
    pub ground: ViewGround,
    /// Scene length units per pixel.
    pub per_pixel: f32,
    /// The largest drawing unit of the worms shown.
    unit: f32,
    /// How far below the first lane the last one lies.
    lanes_below: f32,
    /// The frames' size, pixels.
    size: (u32, u32),
}

/// Where one frame looks: the plane's point at its centre, and where its
/// time is written.
#[derive(Clone, Copy, Debug)]
pub struct Aim {
    /// The frame's centre in the plane.
    pub centre: V2,
    /// The position along the ground under it.
    pub along: f32,
    /// The top left of the time's label in the plane.
    pub label: V2,
}

impl Camera {
    /// The camera for `cast` on frames of `size` pixels showing the
    /// recorder's `samples`.
    pub fn new(cast: &Cast, recorder: &Recorder, samples: &[usize], size: (u32, u32)) -> Self {
        let unit = cast.actors().iter().map(|a| a.unit()).fold(0.0, f32::max);
        let unit = if unit > 0.0 { unit } else { 1.0 };
        let lanes = cast.actors().len().max(1);
        let lanes_below = (lanes - 1) as f32 * LANE * unit;
        let ground = ViewGround::of(&cast.terrain);
        let (width, height) = (size.0 as f32, size.1 as f32);
        // The ghost's lift and the ground's hatching above and below the lanes.
        let lanes_height = lanes_below + 2.0 * unit;
        let [extent_x, extent_y] = first_worm_extent(cast, recorder, samples, &ground);
        let per_pixel = [
            VIEW_WIDTH * unit / width,
            lanes_height / height,
            extent_x / (0.5 * width),
            extent_y / (0.5 * height),
        ]
        .into_iter()
        .fold(0.0, f32::max);
        Self {
            ground,
            per_pixel,
            unit,
            lanes_below,
            size,
        }
    }

    /// Where each frame looks, for the first worm's centre of mass at
    /// `along` the ground in each frame.
    pub fn aims(&self, along: impl IntoIterator<Item = f32>) -> Vec<Aim> {
        // The worm (at most half the frame) stays a twentieth inside it.
        let band = [
            BAND * self.size.0 as f32 * self.per_pixel,
            BAND * self.size.1 as f32 * self.per_pixel,
        ];
        let mut aim: Option<Aim> = None;
        along
            .into_iter()
            .map(|x| {
                // A little above the first worm (the app's framing), or
                // midway down the lanes of several worms.
                let tracked = self.ground.at(x, 0.3 * self.unit - 0.5 * self.lanes_below);
                let shot = *aim.get_or_insert_with(|| self.aim_at(tracked));
                let mut centre = shot.centre;
                for k in 0..2 {
                    let off = tracked[k] - centre[k];
                    if off.abs() > band[k] {
                        // The worm at the band's edge, the frame ahead of it.
                        centre[k] = tracked[k] + band[k] * off.signum();
                    }
                }
                if centre == shot.centre {
                    return shot;
                }
                let moved = self.aim_at(centre);
                aim = Some(moved);
                moved
            })
            .collect()
    }

    /// Aims at `centre`: the time is written at the frame's left edge,
    /// under the last lane there (near what moves, so that a GIF's changed
    /// rows hold it).
    fn aim_at(&self, centre: V2) -> Aim {
        let along = self.ground.along(centre);
        let under = self.ground.at(along, -self.lanes_below - 0.3 * self.unit);
        let left = centre.x - 0.5 * self.size.0 as f32 * self.per_pixel;
        Aim {
            centre,
            along,
            label: V2::new(left, under.y),
        }
    }

    /// How far the ground is drawn either side of the frame's centre, in
    /// a worm's drawing units `unit`: the frame's diagonal, twice the
    /// distance to a corner, since along a bent or steep ground a point
    /// in the frame can lie farther than its straight distance (60° steep,
    /// twice as far).
    pub fn reach(&self, unit: f32) -> f32 {
        let (w, h) = (self.size.0 as f32, self.size.1 as f32);
        w.hypot(h) * self.per_pixel / unit + 1.0
    }
}

/// The largest width and height in the plane of the first worm and its
/// ghost over the frames.
fn first_worm_extent(
    cast: &Cast,
    recorder: &Recorder,
    samples: &[usize],
    ground: &ViewGround,
) -> [f32; 2] {
    let Some(actor) = cast.actors().first() else {
        return [0.0; 2];
    };
    let mut extent = [0.0f32; 2];
    let mut feet = Vec::new();
    for &k in samples {
        let sample = recorder.sample(k, 0);
        actor.feet_into(&sample, &mut feet);
        let look: WormLook = actor.look(0, recorder.times()[k], &sample, &feet);
        let (mut low, mut high) = (V2::repeat(f32::MAX), V2::repeat(f32::MIN));
        for p in look.outline(ground) {
            low = low.inf(&p);
            high = high.sup(&p);
        }
        extent = [extent[0].max(high.x - low.x), extent[1].max(high.y - low.y)];
    }
    extent
}
