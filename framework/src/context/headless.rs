//! A headless GL 4.5 core context: EGL device, no surface, rendering into FBOs.

use super::Context;
use crate::{err, Result};
use glutin::api::egl::{context::PossiblyCurrentContext, device::Device, display::Display};
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::prelude::*;
use std::ffi::CString;
use std::sync::Arc;

/// Owns the EGL display and context; derefs to [`Context`].
pub struct HeadlessContext {
    ctx: Context,
    _egl: PossiblyCurrentContext,
    _display: Display,
}

impl HeadlessContext {
    /// Opens the software rasteriser (Mesa llvmpipe) when present, so that grading
    /// is the same on every machine; `LABS_EGL_DEVICE=hardware` picks the first
    /// other device instead.
    pub fn new() -> Result<Self> {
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
        let attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(4, 5))))
            .build(None);
        // SAFETY: config and attributes come from this display.
        let egl = unsafe { display.create_context(&config, &attributes) }
            .map_err(|e| err!("cannot create a GL 4.5 core context: {e}"))?
            .make_current_surfaceless()
            .map_err(|e| err!("cannot make the GL context current without a surface: {e}"))?;
        // SAFETY: the context is current on this thread.
        let gl = unsafe {
            glow::Context::from_loader_function(|name| {
                let name = CString::new(name).expect("GL names have no NUL");
                display.get_proc_address(&name)
            })
        };
        Ok(Self {
            ctx: Context::from_glow(Arc::new(gl)),
            _egl: egl,
            _display: display,
        })
    }
}

impl std::ops::Deref for HeadlessContext {
    type Target = Context;
    fn deref(&self) -> &Context {
        &self.ctx
    }
}
