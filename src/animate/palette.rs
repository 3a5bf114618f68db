//! The 256 colours every frame is reduced to, the same for all frames and
//! both formats, so that nothing flickers from frame to frame: the
//! picture's own colours exactly, their blends with the background (the
//! strokes' anti-aliased edges), the links' and cells' colour scales, and
//! a colour cube and a grey ramp for the rest (text, the ghost over other
//! strokes). A pixel takes the nearest entry.

use std::sync::LazyLock;

use crate::picture::{self, BACKGROUND, Colour};

/// The picture's opaque colours, first in the palette.
const OWN: [Colour; 14] = [
    BACKGROUND,
    picture::WHITE,
    picture::GROUND,
    picture::RESTING,
    picture::SLIDING,
    picture::SHORT,
    picture::LONG,
    picture::RELAXED,
    picture::ICE,
    picture::FRICTION,
    picture::VISCOUS,
    picture::GROUND_MARK,
    picture::BRAKE_MARK,
    picture::THROTTLE_MARK,
];

/// The entry no pixel is given: a GIF frame's pixels that did not change.
pub const TRANSPARENT: u8 = 255;

/// A fixed palette of 256 RGB colours.
pub struct Palette {
    colours: Vec<[u8; 3]>,
}

static FIXED: LazyLock<Palette> = LazyLock::new(Palette::build);

impl Palette {
    /// The one palette of every animation.
    pub fn fixed() -> &'static Palette {
        &FIXED
    }

    fn build() -> Self {
        let mut colours: Vec<Colour> = OWN.to_vec();
        // The ghost over the background.
        colours.push(BACKGROUND.mix(picture::GHOST, picture::GHOST.rgba[3]));
        // Anti-aliased edges: every colour a quarter, half and three
        // quarters over the background.
        for colour in &OWN[1..] {
            colours.extend([0.25, 0.5, 0.75].map(|t| BACKGROUND.mix(*colour, t)));
        }
        // A link's scale and a cell's two.
        colours.extend((1..32).map(|k| picture::SHORT.mix(picture::LONG, k as f32 / 32.0)));
        for end in [picture::SHORT, picture::LONG] {
            colours.extend((1..16).map(|k| picture::RELAXED.mix(end, k as f32 / 16.0)));
        }
        let mut colours: Vec<[u8; 3]> = colours.into_iter().map(to_bytes).collect();
        let cube = [0u8, 64, 128, 192, 255];
        for r in cube {
            for g in cube {
                colours.extend(cube.map(|b| [r, g, b]));
            }
        }
        let mut grey = 8u8;
        while colours.len() < 256 {
            colours.push([grey; 3]);
            grey = grey.saturating_add(20);
        }
        colours.truncate(256);
        Self { colours }
    }

    /// The palette as the formats store it: r, g, b for each entry.
    pub fn bytes(&self) -> Vec<u8> {
        self.colours.iter().flatten().copied().collect()
    }

    /// The entry nearest to `rgb` (the first of equals).
    fn nearest(&self, rgb: [u8; 3]) -> u8 {
        let distance = |c: &[u8; 3]| -> i32 {
            (0..3)
                .map(|k| (i32::from(c[k]) - i32::from(rgb[k])).pow(2))
                .sum()
        };
        let drawn = self.colours.iter().take(usize::from(TRANSPARENT));
        let best = drawn.enumerate().min_by_key(|(k, c)| (distance(c), *k));
        best.map_or(0, |(k, _)| k as u8)
    }

    /// A frame of `width` RGB pixels a row as palette indices.
    pub fn indices(&self, rgb: &[u8], width: usize) -> Vec<u8> {
        KNOWN_HERE.with_borrow_mut(|known| self.indices_with(rgb, width, known))
    }

    fn indices_with(&self, rgb: &[u8], width: usize, known: &mut Known) -> Vec<u8> {
        let mut indices = Vec::with_capacity(rgb.len() / 3);
        let empty = to_bytes(BACKGROUND).repeat(BLOCK);
        let background = self.nearest(to_bytes(BACKGROUND));
        for row in rgb.chunks_exact(3 * width) {
            // Most blocks of a row are the background alone.
            for block in row.chunks(3 * BLOCK) {
                if block == &empty[..block.len()] {
                    indices.resize(indices.len() + block.len() / 3, background);
                    continue;
                }
                for pixel in block.chunks_exact(3) {
                    indices.push(known.index(self, [pixel[0], pixel[1], pixel[2]]));
                }
            }
        }
        indices
    }
}

/// Pixels compared with the background at once.
const BLOCK: usize = 16;
thread_local! {
    /// This thread's colours found so far (of the fixed palette only).
    static KNOWN_HERE: std::cell::RefCell<Known> = std::cell::RefCell::new(Known::default());
}

/// Entries of [`Known`].
const KNOWN: usize = 1 << 14;

/// The entries found for recent colours: a direct-mapped cache kept from
/// frame to frame (a thread's own), since the frames share their few
/// thousand colours (anti-aliased edges) and a search or a hash for each
/// pixel costs more than the rest of the reduction.
struct Known {
    slots: Vec<(u32, u8)>,
}

impl Default for Known {
    fn default() -> Self {
        Self {
            slots: vec![(u32::MAX, 0); KNOWN],
        }
    }
}

impl Known {
    fn index(&mut self, palette: &Palette, rgb: [u8; 3]) -> u8 {
        let key = u32::from_be_bytes([0, rgb[0], rgb[1], rgb[2]]);
        let slot = (key.wrapping_mul(0x9E37_79B1) >> 18) as usize % KNOWN;
        match self.slots[slot] {
            (k, index) if k == key => index,
            _ => {
                let index = palette.nearest(rgb);
                self.slots[slot] = (key, index);
                index
            }
        }
    }
}

/// A colour's 8-bit sRGB channels (its alpha dropped).
pub fn to_bytes(colour: Colour) -> [u8; 3] {
    let [r, g, b, _] = colour.rgba;
    [r, g, b].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
}
