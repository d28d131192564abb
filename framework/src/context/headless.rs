//! A headless GL core context (4.1 or later), rendering into FBOs: on an EGL
//! device without a surface where there is one (Mesa; llvmpipe, the official
//! grader), else on a hidden window of the desktop's own GL (macOS, Windows, a
//! Linux without Mesa's EGL). `LABS_CONTEXT=egl` or `=window` forces one.

use super::Context;
use crate::{err, Result};
use glutin::api::egl::{device::Device, display::Display};
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::prelude::*;

/// Owns what keeps the context alive (the EGL display and context, or the
/// hidden window); derefs to [`Context`].
pub struct HeadlessContext {
    ctx: Context,
    _keep: Box<dyn std::any::Any>,
}

thread_local! {
    /// winit makes one event loop a process: the hidden windows of a thread share it.
    static EVENT_LOOP: std::cell::RefCell<Option<winit::event_loop::EventLoop<()>>> =
        const { std::cell::RefCell::new(None) };
}

impl HeadlessContext {
    pub fn new() -> Result<Self> {
        match std::env::var("LABS_CONTEXT").as_deref() {
            Ok("egl") => Self::egl(),
            Ok("window") => Self::hidden_window(),
            Ok(other) => Err(err!("LABS_CONTEXT={other}: expected `egl` or `window`")),
            Err(_) => Self::egl().or_else(|egl| {
                Self::hidden_window().map_err(|w| {
                    err!("no GL context: on an EGL device, {egl}; on a hidden window, {w}")
                })
            }),
        }
    }

    /// A hidden window's context: the desktop's own driver (the report names it).
    pub fn hidden_window() -> Result<Self> {
        EVENT_LOOP.with(|cell| {
            let mut slot = cell.borrow_mut();
            if slot.is_none() {
                *slot = Some(super::platform::any_thread_event_loop()?);
            }
            let event_loop = slot.as_ref().expect("just made");
            let attributes = winit::window::Window::default_attributes()
                .with_title("labs (grading)")
                .with_visible(false)
                .with_inner_size(winit::dpi::PhysicalSize::new(64, 64));
            let s = super::platform::window_context(
                super::platform::Loop::Idle(event_loop),
                attributes,
            )?;
            Ok(Self {
                ctx: s.gl.clone(),
                _keep: Box::new(s),
            })
        })
    }

    /// Opens the software rasteriser (Mesa llvmpipe) when present, so that grading
    /// is the same on every machine; `LABS_EGL_DEVICE=hardware` picks the first
    /// other device instead.
    pub fn egl() -> Result<Self> {
        let devices: Vec<Device> = Device::query_devices()
            .map_err(|e| {
                err!("no EGL devices ({e}); install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri)")
            })?
            .collect();
        let want_hw = std::env::var("LABS_EGL_DEVICE").is_ok_and(|v| v == "hardware");
        let is_sw = |d: &Device| d.extensions().contains("EGL_MESA_device_software");
        let device = devices
            .iter()
            .find(|d| is_sw(d) != want_hw)
            .or(devices.first())
            .ok_or_else(|| {
                err!("EGL found no device; install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri)")
            })?;
        // SAFETY: no DRM fd is passed; the device comes from the query above.
        let display = unsafe { Display::with_device(device, None) }
            .map_err(|e| err!("cannot open an EGL display on the device: {e}"))?;
        let template = ConfigTemplateBuilder::new()
            .with_alpha_size(8)
            .with_surface_type(ConfigSurfaceTypes::empty())
            .build();
        // SAFETY: the display is valid for the lifetime of the configs.
        let config = unsafe { display.find_configs(template) }
            .map_err(|e| err!("no EGL config: {e}"))?
            .next()
            .ok_or_else(|| err!("no surfaceless EGL config on this device"))?;
        let (attributes, (major, minor)) = super::core_attributes(None)?;
        // SAFETY: config and attributes come from this display.
        let egl = unsafe { display.create_context(&config, &attributes) }
            .map_err(|e| err!("cannot create a GL {major}.{minor} core context: {e}"))?
            .make_current_surfaceless()
            .map_err(|e| err!("cannot make the GL context current without a surface: {e}"))?;
        Ok(Self {
            ctx: super::load(&display, "device"),
            _keep: Box::new((egl, display)),
        })
    }
}

impl std::ops::Deref for HeadlessContext {
    type Target = Context;
    fn deref(&self) -> &Context {
        &self.ctx
    }
}
