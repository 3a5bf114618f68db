//! Whether a window can open here: asked before Bevy builds its winit event
//! loop, so that a server or a container without a display gets one line
//! that says what to do instead of winit's panic.

use std::panic::AssertUnwindSafe;
use std::sync::Once;

use bevy::app::PluginGroupBuilder;
use bevy::prelude::*;

use super::AppError;

/// What Bevy's winit plugin panics with when the event loop cannot start.
const EVENT_LOOP_PANIC: &str = "Failed to build event loop";

/// The display the app's window would open on: an error when there is
/// none. This build talks to the window system through X11 only (the
/// `bevy/x11` feature), so it needs `DISPLAY` (a Wayland session provides
/// one through XWayland); other systems are left to winit.
pub fn check_display() -> Result<(), AppError> {
    #[cfg(all(unix, not(target_vendor = "apple"), not(target_os = "android")))]
    {
        let set = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
        if !set("DISPLAY") {
            let why = if set("WAYLAND_DISPLAY") || set("WAYLAND_SOCKET") {
                "DISPLAY is not set, and this vermis opens its window through X11 (XWayland)"
            } else {
                "no display to open the window on (neither DISPLAY nor WAYLAND_DISPLAY is set)"
            };
            return Err(AppError::NoDisplay(why.to_string()));
        }
    }
    Ok(())
}

/// Adds `plugins` (Bevy's default plugins) to `app`; a display that is set
/// but does not answer (an X server that is gone) makes winit's event loop
/// fail inside them, which becomes [`AppError::NoDisplay`] instead of a
/// panic and its backtrace.
pub fn add_window_plugins(app: &mut App, plugins: PluginGroupBuilder) -> Result<(), AppError> {
    quiet_event_loop_panic();
    std::panic::catch_unwind(AssertUnwindSafe(|| {
        app.add_plugins(plugins);
    }))
    .map_err(|payload| {
        let message = (payload.downcast_ref::<String>().map(String::as_str))
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or_default();
        if !message.starts_with(EVENT_LOOP_PANIC) {
            std::panic::resume_unwind(payload);
        }
        let display = std::env::var("DISPLAY").unwrap_or_default();
        AppError::NoDisplay(format!("the display `{display}` did not open ({message})"))
    })
}

/// Keeps the panic hook from printing the event loop's panic, which
/// [`add_window_plugins`] reports as an error; every other panic is printed
/// as before.
fn quiet_event_loop_panic() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !info
                .payload_as_str()
                .unwrap_or_default()
                .starts_with(EVENT_LOOP_PANIC)
            {
                previous(info);
            }
        }));
    });
}
