//! The window's event loop: eframe's, run so that a window destroyed from outside (`xdotool
//! windowclose`, a window manager that kills it) ends the app with status 0 and no panic.
//!
//! eframe 0.37 ignores winit's `WindowEvent::Destroyed` and paints on; each frame asks winit
//! where the window is and how large, and winit 0.30 unwraps the X server's BadWindow and
//! panics (the unwraps of winit issue #3686). Two guards stand in for a patched winit:
//! - between frames, the handler here sees `Destroyed` (winit reads X events before it asks for
//!   the frames they cause), ends the loop and hands eframe no further event, not even
//!   `exiting`, whose save asks the vanished window for its geometry too;
//! - during a frame, which cannot be stopped halfway, a thread with its own X connection waits
//!   for the window's DestroyNotify and ends the process at once with `_exit(0)`, before the
//!   frame's next question to the window (its end asks the size again): the server sends the
//!   event when it destroys the window, ahead of any later reply.
//!
//! The scene was kept for the next session a second after its last edit settled, as under
//! `kill`; eframe's own state (window geometry, recent files) is not written that time.

use std::sync::Mutex;

use winit::application::ApplicationHandler;
use winit::event::{DeviceEvent, DeviceId, StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::WindowId;

/// eframe's last error: it logs why it ended the loop (no adapter, no surface) and returns
/// nothing to a loop it does not run itself.
static ENDED_BY: Mutex<Option<String>> = Mutex::new(None);

/// A logger that keeps the errors eframe logs, for [`run`]'s message.
struct KeepsEframeErrors;

impl log::Log for KeepsEframeErrors {
    /// Only errors from eframe itself.
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        metadata.level() == log::Level::Error && metadata.target().starts_with("eframe")
    }

    /// Keeps the record's text as the reason the loop ended.
    fn log(&self, record: &log::Record<'_>) {
        if self.enabled(record.metadata()) {
            let text = record.args().to_string();
            let text = text.strip_prefix("Exiting because of error: ").unwrap_or(&text);
            *ENDED_BY.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(text.to_owned());
        }
    }

    /// Nothing is buffered.
    fn flush(&self) {}
}

/// Forwards every event to eframe until its first window (the root viewport) is destroyed,
/// then ends the loop and forwards nothing more.
struct EndsWhenDestroyed<'a> {
    eframe: eframe::EframeWinitApplication<'a>,
    /// The window of the first window event: the root viewport, created before any other.
    root: Option<WindowId>,
    destroyed: bool,
}

impl<'a> EndsWhenDestroyed<'a> {
    /// eframe, while its window lives.
    fn live(&mut self) -> Option<&mut eframe::EframeWinitApplication<'a>> {
        (!self.destroyed).then_some(&mut self.eframe)
    }
}

impl ApplicationHandler<eframe::UserEvent> for EndsWhenDestroyed<'_> {
    /// Forwarded while the window lives.
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(eframe) = self.live() {
            eframe.resumed(event_loop);
        }
    }

    /// Ends the loop when the root window is destroyed; forwards every other event.
    fn window_event(&mut self, event_loop: &ActiveEventLoop, window_id: WindowId, event: WindowEvent) {
        let root = *self.root.get_or_insert(window_id);
        if matches!(event, WindowEvent::Destroyed) && window_id == root {
            self.destroyed = true;
            event_loop.exit();
        }
        if let Some(eframe) = self.live() {
            eframe.window_event(event_loop, window_id, event);
        }
    }

    /// Forwarded while the window lives.
    fn new_events(&mut self, event_loop: &ActiveEventLoop, cause: StartCause) {
        if let Some(eframe) = self.live() {
            eframe.new_events(event_loop, cause);
        }
    }

    /// Forwarded while the window lives.
    fn user_event(&mut self, event_loop: &ActiveEventLoop, event: eframe::UserEvent) {
        if let Some(eframe) = self.live() {
            eframe.user_event(event_loop, event);
        }
    }

    /// Forwarded while the window lives.
    fn device_event(&mut self, event_loop: &ActiveEventLoop, device_id: DeviceId, event: DeviceEvent) {
        if let Some(eframe) = self.live() {
            eframe.device_event(event_loop, device_id, event);
        }
    }

    /// Forwarded while the window lives.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(eframe) = self.live() {
            eframe.about_to_wait(event_loop);
        }
    }

    /// Forwarded while the window lives.
    fn suspended(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(eframe) = self.live() {
            eframe.suspended(event_loop);
        }
    }

    /// Forwarded (eframe saves its state and the scene) unless the window is gone.
    fn exiting(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(eframe) = self.live() {
            eframe.exiting(event_loop);
        }
    }

    /// Forwarded while the window lives.
    fn memory_warning(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(eframe) = self.live() {
            eframe.memory_warning(event_loop);
        }
    }
}

/// Runs the app as `eframe::run_native` would, until its window is closed or destroyed; `Err`
/// says why eframe ended it (the window or its GPU surface could not be made).
pub fn run(app_id: &str, native: eframe::NativeOptions, creator: eframe::AppCreator<'_>) -> Result<(), String> {
    // A logger set before (there is none in this binary) keeps its place; the reason is then
    // unknown but the failure is still reported below.
    if log::set_logger(&KeepsEframeErrors).is_ok() {
        log::set_max_level(log::LevelFilter::Error);
    }
    let event_loop = EventLoop::<eframe::UserEvent>::with_user_event()
        .build()
        .map_err(|e| e.to_string())?;
    let creator: eframe::AppCreator<'_> = Box::new(move |cc| {
        exit_when_destroyed(cc);
        creator(cc)
    });
    let mut handler = EndsWhenDestroyed {
        eframe: eframe::create_native(app_id, native, creator, &event_loop),
        root: None,
        destroyed: false,
    };
    event_loop.run_app(&mut handler).map_err(|e| e.to_string())?;
    match ENDED_BY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .take()
    {
        Some(reason) => Err(reason),
        None => Ok(()),
    }
}

/// Starts a thread that ends the process with status 0 as soon as the X server destroys the
/// app's window; without an X11 window or a second connection nothing is watched (the loop's
/// own guard still ends it between frames).
fn exit_when_destroyed(cc: &eframe::CreationContext<'_>) {
    use raw_window_handle::{HasWindowHandle as _, RawWindowHandle};
    use x11rb::connection::Connection as _;
    use x11rb::protocol::Event;
    use x11rb::protocol::xproto::{ChangeWindowAttributesAux, ConnectionExt as _, EventMask};
    let window = match cc.window_handle().map(|h| h.as_raw()) {
        Ok(RawWindowHandle::Xlib(h)) => h.window as u32,
        Ok(RawWindowHandle::Xcb(h)) => h.window.get(),
        _ => return,
    };
    let Ok((connection, _)) = x11rb::connect(None) else {
        return;
    };
    let watched = ChangeWindowAttributesAux::new().event_mask(EventMask::STRUCTURE_NOTIFY);
    if connection
        .change_window_attributes(window, &watched)
        .map_err(x11rb::errors::ReplyError::from)
        .and_then(x11rb::cookie::VoidCookie::check)
        .is_err()
    {
        return;
    }
    wait_for_the_watcher_on_a_vanished_window(window);
    std::thread::spawn(move || {
        while let Ok(event) = connection.wait_for_event() {
            if matches!(event, Event::DestroyNotify(e) if e.window == window) {
                // SAFETY: _exit takes no pointers; it ends every thread at once, so no frame
                // goes on to ask the vanished window anything.
                unsafe { libc::_exit(0) };
            }
        }
    });
}

/// A frame that asks the X server about the window just as it is destroyed can reach winit's
/// unwrap of the BadWindow or BadDrawable reply (winit issue #3686) before the watcher reads
/// the DestroyNotify the server sent first: such a panic, about this window only, waits for the
/// watcher's `_exit(0)` instead of printing; any other panic, or one the watcher does not end,
/// goes to the hook before.
fn wait_for_the_watcher_on_a_vanished_window(window: u32) {
    let previous = std::panic::take_hook();
    let about_window = format!("bad_value: {window},");
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or_default();
        if message.contains("X11Error") && message.contains(&about_window) {
            std::thread::sleep(std::time::Duration::from_secs(2));
        }
        previous(info);
    }));
}
