//! What differs between desktops, in one place. glutin picks the platform's own
//! API (GLX on Linux/X11, WGL on Windows, CGL on macOS; the features per target
//! are in `framework/Cargo.toml`) and falls back to EGL; this module makes a GL
//! core context on a winit window, shown (`labs run`) or hidden (grading where
//! no EGL device exists). Nothing else in the project names a platform.

use super::Context;
use crate::{err, Result};
use glutin::config::ConfigTemplateBuilder;
use glutin::context::PossiblyCurrentContext;
use glutin::display::GetGlDisplay;
use glutin::prelude::*;
use glutin::surface::{Surface, SurfaceAttributesBuilder, WindowSurface};
use raw_window_handle::HasWindowHandle;
use std::num::NonZeroU32;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowAttributes};

/// A window with a current GL context on its surface.
pub struct GlSurface {
    pub window: Window,
    pub surface: Surface<WindowSurface>,
    pub context: PossiblyCurrentContext,
    pub gl: Context,
}

/// The event loop a window is made on: a running one's (`labs run`), or one
/// that is never run (a hidden window's).
pub enum Loop<'a> {
    Active(&'a ActiveEventLoop),
    Idle(&'a EventLoop<()>),
}

/// Opens a window of `attributes` and a GL core context of the requested
/// version (see [`super::requested_version`]) current on it.
pub fn window_context(event_loop: Loop, attributes: WindowAttributes) -> Result<GlSurface> {
    let template = || {
        ConfigTemplateBuilder::new()
            .with_depth_size(24)
            .with_stencil_size(8)
    };
    let builder = || {
        glutin_winit::DisplayBuilder::new()
            .with_preference(glutin_winit::ApiPreference::FallbackEgl)
            .with_window_attributes(Some(attributes.clone()))
    };
    let pick = |mut configs: Box<dyn Iterator<Item = glutin::config::Config> + '_>| {
        configs.next().expect("at least one GL config")
    };
    let (window, config) = match event_loop {
        Loop::Active(l) => builder().build(l, template(), pick),
        Loop::Idle(l) => builder().build(l, template(), pick),
    }
    .map_err(|e| err!("no GL configuration for a window: {e}"))?;
    let display = config.display();
    let window = match window {
        Some(w) => w,
        None => match event_loop {
            Loop::Active(l) => glutin_winit::finalize_window(l, attributes, &config),
            Loop::Idle(l) => glutin_winit::finalize_window(l, attributes, &config),
        }
        .map_err(|e| err!("cannot create the window: {e}"))?,
    };
    let raw = window
        .window_handle()
        .map_err(|e| err!("window handle: {e}"))?
        .as_raw();
    let (ctx_attributes, (major, minor)) = super::core_attributes(Some(raw))?;
    // SAFETY: the config and the window handle come from this display.
    let not_current = unsafe { display.create_context(&config, &ctx_attributes) }
        .map_err(|e| err!("cannot create a GL {major}.{minor} core context: {e}"))?;
    let (w, h): (u32, u32) = window.inner_size().into();
    let surface_attributes = SurfaceAttributesBuilder::<WindowSurface>::new().build(
        raw,
        NonZeroU32::new(w).unwrap_or(NonZeroU32::MIN),
        NonZeroU32::new(h).unwrap_or(NonZeroU32::MIN),
    );
    // SAFETY: as above.
    let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
        .map_err(|e| err!("cannot create the window surface: {e}"))?;
    let context = not_current
        .make_current(&surface)
        .map_err(|e| err!("cannot make the GL context current: {e}"))?;
    let gl = super::load(&display, "window");
    Ok(GlSurface {
        window,
        surface,
        context,
        gl,
    })
}

/// An event loop for a hidden window, on whatever thread asks: winit wants the
/// main thread unless told otherwise, which Linux and Windows allow and macOS
/// does not (there, the grading workers make their context on the main thread).
pub fn any_thread_event_loop() -> Result<EventLoop<()>> {
    let mut builder = EventLoop::builder();
    #[cfg(all(unix, not(target_os = "macos")))]
    {
        use winit::platform::x11::EventLoopBuilderExtX11;
        EventLoopBuilderExtX11::with_any_thread(&mut builder, true);
    }
    #[cfg(windows)]
    {
        use winit::platform::windows::EventLoopBuilderExtWindows;
        builder.with_any_thread(true);
    }
    builder
        .build()
        .map_err(|e| err!("cannot start a window event loop: {e}"))
}
