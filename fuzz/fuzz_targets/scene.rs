//! Any text as a scene file: it must parse and run, or be refused with a
//! located error, or stop with a reported blow-up. A panic, an abort (out of
//! memory included) or a hang is a crash.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use vermis::scene::Scene;
use vermis::session::Session;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scene) = Scene::parse(text, Path::new("fuzz.ron")) {
        let mut session = Session::new(scene);
        for _ in 0..10 {
            session.advance();
        }
    }
});
