use std::time::Instant;
use vermis::scene::Scene;
use vermis::session::Session;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let scene = Scene::load(std::path::Path::new(&path)).unwrap();
    let mut s = Session::new(scene.clone());
    let n = 600;
    let t0 = Instant::now();
    for _ in 0..n {
        s.advance();
    }
    let full = t0.elapsed().as_secs_f64() / n as f64;
    let mut s = Session::new(scene.clone());
    let t0 = Instant::now();
    for _ in 0..n {
        s.drive();
        s.step();
    }
    let world = t0.elapsed().as_secs_f64() / n as f64;
    let mut s = Session::new(scene);
    let t0 = Instant::now();
    for _ in 0..n {
        for th in s.theories.iter_mut() {
            th.advance(1.0 / 60.0);
        }
    }
    let theory = t0.elapsed().as_secs_f64() / n as f64;
    println!(
        "full {:.1} us  world {:.1} us  theory {:.1} us",
        full * 1e6,
        world * 1e6,
        theory * 1e6
    );
}
