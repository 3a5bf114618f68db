//! The terrain's foot query, the one geometric query Vermis answers every
//! step for every point on a curved terrain (where a ball centred at c
//! touches the profile): Vermis's own walk from the segment the foot was in
//! the step before, against parry's polyline projection (a BVH descent from
//! the root) on the same polyline. Both must agree; the bench prints the
//! largest difference before timing them.
//!
//! `cargo bench --bench terrain`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use parry2d_f64::math::Vector;
use parry2d_f64::query::PointQueryWithLocation;
use parry2d_f64::shape::{Polyline, SegmentPointLocation};
use vermis::terrain::{NO_SEGMENT, Profile};

/// Vertices of the polyline hill: y = 0.3 sin(x/2) on [0, 40].
const VERTICES: usize = 2001;
/// A worm's points, 1 apart, ridden 1e-3 forward per query (a step's worth).
const POINTS: usize = 7;
/// Steps of the worm's ride (the cycle of queries the benches repeat).
const STEPS: usize = 10_000;

fn hill() -> Vec<(f64, f64)> {
    (0..VERTICES)
        .map(|k| {
            let x = 40.0 * k as f64 / (VERTICES - 1) as f64;
            (x, 0.3 * (0.5 * x).sin())
        })
        .collect()
}

/// Arc length at the start of every segment of `points`.
fn arc_lengths(points: &[(f64, f64)]) -> Vec<f64> {
    let mut s = vec![0.0];
    for pair in points.windows(2) {
        let (dx, dy) = (pair[1].0 - pair[0].0, pair[1].1 - pair[0].1);
        s.push(s.last().unwrap() + dx.hypot(dy));
    }
    s
}

/// The arc length of parry's projection of `centre` onto `polyline`.
fn parry_foot(polyline: &Polyline, starts: &[f64], centre: Vector) -> f64 {
    let (_, (segment, location)) = polyline.project_local_point_and_get_location(centre, false);
    let segment = segment as usize;
    match location {
        SegmentPointLocation::OnVertex(v) => starts[segment + v as usize],
        SegmentPointLocation::OnEdge([_, u]) => {
            starts[segment] + u * (starts[segment + 1] - starts[segment])
        }
    }
}

/// Centres a little above the hill at the points' places after `step` steps.
fn centres(profile: &Profile, step: usize) -> impl Iterator<Item = [f64; 2]> + '_ {
    (0..POINTS).map(move |i| {
        let place = profile.at(10.0 + i as f64 + 1e-3 * step as f64);
        let [nx, ny] = [-place.tangent[1], place.tangent[0]];
        [place.x + 0.02 * nx, place.y + 0.02 * ny]
    })
}

fn foot_query(c: &mut Criterion) {
    let points = hill();
    let profile = Profile::polyline(&points).expect("a valid hill");
    let vertices = points.iter().map(|&(x, y)| Vector::new(x, y)).collect();
    let polyline = Polyline::new(vertices, None);
    let starts = arc_lengths(&points);
    let path: Vec<[f64; 2]> = (0..STEPS)
        .flat_map(|step| centres(&profile, step))
        .collect();
    let worst = path
        .iter()
        .map(|&c| (profile.foot(c) - parry_foot(&polyline, &starts, Vector::new(c[0], c[1]))).abs())
        .fold(0.0, f64::max);
    println!("largest difference between the two feet: {worst:.2e}");

    let mut group = c.benchmark_group("terrain_foot_7_points");
    group.bench_function("vermis_walk_from_last_segment", |b| {
        let mut segments = [NO_SEGMENT; POINTS];
        let mut steps = path.chunks(POINTS).cycle();
        b.iter(|| {
            for (&c, segment) in steps.next().unwrap().iter().zip(&mut segments) {
                black_box(profile.foot_place_near(c, segment));
            }
        });
    });
    group.bench_function("parry_polyline_projection", |b| {
        let mut steps = path.chunks(POINTS).cycle();
        b.iter(|| {
            for &c in steps.next().unwrap() {
                black_box(parry_foot(&polyline, &starts, Vector::new(c[0], c[1])));
            }
        });
    });
    group.finish();
}

criterion_group!(benches, foot_query);
criterion_main!(benches);
