//! The windowed context: winit 0.30's `ApplicationHandler`, a GL core context (4.1 or later)
//! through glutin-winit, and an egui side panel (egui_glow), after egui's
//! `pure_glow` example. A lab supplies a [`WindowApp`]; this file does the rest.

use crate::camera::OrbitCamera;
use crate::{err, Context, Result};
use glutin::context::PossiblyCurrentContext;
use glutin::prelude::*;
use glutin::surface::{Surface, WindowSurface};
use std::num::NonZeroU32;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

/// What a lab puts in a window.
pub trait WindowApp {
    fn title(&self) -> String;
    /// The side panel: variants, parameters, view modes, notes.
    fn panel(&mut self, ui: &mut egui::Ui, gl: &Context);
    /// Draws the scene into the viewport `(x, y, width, height)` of the default framebuffer.
    fn draw(&mut self, gl: &Context, viewport: (i32, i32, i32, i32));
    /// The camera that mouse drags and the wheel move, if any.
    fn camera(&mut self) -> Option<&mut OrbitCamera>;
    /// Whether `draw` found something the panel should show (a measurement it
    /// made): the runner then draws one more frame, panel first.
    fn redraw_again(&mut self) -> bool {
        false
    }
    /// Called every [`crate::watch::INTERVAL`] or so, drawing or not: whether
    /// the app needs a frame (a file it watches was saved).
    fn poll(&mut self) -> bool {
        false
    }
    /// What the app shows over the 3D view `view` (in egui points), after the panel.
    fn overlay(&mut self, _ctx: &egui::Context, _view: egui::Rect) {}
    /// Whether the app waits for work of its own (a grade): `--screenshot`
    /// waits for it to end.
    fn busy(&self) -> bool {
        false
    }
    /// The app's state for `labs run --report` (tests read it), as JSON.
    fn report(&mut self) -> serde_json::Value {
        serde_json::Value::Null
    }
}

struct GlWindow {
    window: Window,
    surface: Surface<WindowSurface>,
    context: PossiblyCurrentContext,
    gl: Context,
    egui: egui_glow::EguiGlow,
}

/// Where `labs run --screenshot` saves the window, once it has drawn
/// [`SCREENSHOT_FRAME`] frames (then the window closes).
static SCREENSHOT: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
const SCREENSHOT_FRAME: u32 = 5;

/// Makes the next window save itself to `path` after a few frames and close:
/// for tests and for pictures of the window itself.
pub fn screenshot_to(path: std::path::PathBuf) {
    let _ = SCREENSHOT.set(path);
}

/// Where `labs run --report` writes the window's state after each frame.
static REPORT: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();

/// Makes the next window write, after each frame it draws, a JSON object to
/// `path` (replaced whole, never half written): the frame's number, the
/// process's id, a hash of the 3D view's pixels, and the app's [`WindowApp::report`]. For tests that
/// drive a running window.
pub fn report_to(path: std::path::PathBuf) {
    let _ = REPORT.set(path);
}

/// Where `labs run --ready` says the first frame is drawn.
static READY: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();

/// Makes the next window write `{"pid": …}` to `path` once its first frame is
/// drawn: how `labs watch` knows the reopened window is up, without
/// `--report`'s read-back of every frame.
pub fn ready_to(path: std::path::PathBuf) {
    let _ = READY.set(path);
}

/// Where `labs run --resume` keeps the window's settings (see [`resume_file`]).
static RESUME: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();

/// Makes the next window start from the settings saved in `path` (its scene,
/// camera and view), if the file exists, and save them there whenever they
/// change: `labs watch` reopens a rebuilt lab where it was.
pub fn resume_from(path: std::path::PathBuf) {
    let _ = RESUME.set(path);
}

/// The file [`resume_from`] named, if any.
pub fn resume_file() -> Option<&'static std::path::Path> {
    RESUME.get().map(|p| p.as_path())
}

struct Runner<'a> {
    app: Box<dyn WindowApp + 'a>,
    frames: u32,
    state: Option<GlWindow>,
    error: Option<crate::Error>,
    dragging: bool,
    last_cursor: Option<(f64, f64)>,
    panel_width_px: f32,
}

/// Opens the window and runs until it is closed.
pub fn run<'a>(app: Box<dyn WindowApp + 'a>) -> Result<()> {
    let event_loop = EventLoop::new()
        .map_err(|e| err!("cannot open a window ({e}); without a display use `labs render`"))?;
    let mut runner = Runner {
        app,
        frames: 0,
        state: None,
        error: None,
        dragging: false,
        last_cursor: None,
        panel_width_px: 0.0,
    };
    event_loop
        .run_app(&mut runner)
        .map_err(|e| err!("window event loop: {e}"))?;
    match runner.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn create(event_loop: &ActiveEventLoop, title: &str) -> Result<GlWindow> {
    let attributes = Window::default_attributes()
        .with_title(title)
        .with_inner_size(winit::dpi::LogicalSize::new(1200.0, 760.0));
    let s = crate::context::platform::window_context(
        crate::context::platform::Loop::Active(event_loop),
        attributes,
    )?;
    let _ = s.surface.set_swap_interval(
        &s.context,
        glutin::surface::SwapInterval::Wait(NonZeroU32::MIN),
    );
    let egui = egui_glow::EguiGlow::new(event_loop, s.gl.glow().clone(), None, None, true);
    Ok(GlWindow {
        window: s.window,
        surface: s.surface,
        context: s.context,
        gl: s.gl,
        egui,
    })
}

impl ApplicationHandler for Runner<'_> {
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(s) = &self.state {
            if self.app.poll() {
                s.window.request_redraw();
            }
        }
        event_loop.set_control_flow(winit::event_loop::ControlFlow::WaitUntil(
            std::time::Instant::now() + crate::watch::INTERVAL,
        ));
    }

    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match create(event_loop, &self.app.title()) {
            Ok(s) => self.state = Some(s),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(s) = self.state.as_mut() else { return };
        let response = s.egui.on_window_event(&s.window, &event);
        match &event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => {
                event_loop.exit();
                return;
            }
            WindowEvent::Resized(size) => {
                if let (Some(w), Some(h)) =
                    (NonZeroU32::new(size.width), NonZeroU32::new(size.height))
                {
                    s.surface.resize(&s.context, w, h);
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => {
                self.dragging = *state == ElementState::Pressed && !response.consumed;
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let (true, Some(last), Some(cam)) =
                    (self.dragging, self.last_cursor, self.app.camera())
                {
                    cam.drag((p.0 - last.0) as f32, (p.1 - last.1) as f32);
                    s.window.request_redraw();
                }
                self.last_cursor = Some(p);
            }
            WindowEvent::MouseWheel { delta, .. } if !response.consumed => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                if let Some(cam) = self.app.camera() {
                    cam.zoom(steps);
                    s.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => {
                let app = &mut self.app;
                let gl = s.gl.clone();
                let mut panel_width = 0.0;
                s.egui.run(&s.window, |ui| {
                    let r = egui::Panel::left("lab_panel")
                        .min_size(260.0)
                        .show(ui, |ui| app.panel(ui, &gl));
                    panel_width = r.response.rect.width() * ui.ctx().pixels_per_point();
                    let mut view = ui.ctx().content_rect();
                    view.min.x = r.response.rect.right();
                    app.overlay(ui.ctx(), view);
                });
                self.panel_width_px = panel_width;
                let size = s.window.inner_size();
                let x = self.panel_width_px.round() as i32;
                let viewport = (
                    x,
                    0,
                    (size.width as i32 - x).max(1),
                    size.height.max(1) as i32,
                );
                self.app.draw(&s.gl, viewport);
                if let Some(path) = REPORT.get() {
                    if let Err(e) = write_report(&s.gl, viewport, self.frames, &mut *self.app, path)
                    {
                        self.error = Some(e);
                        event_loop.exit();
                        return;
                    }
                }
                s.egui.paint(&s.window);
                self.frames += 1;
                if let (1, Some(path)) = (self.frames, READY.get()) {
                    let pid = serde_json::json!({ "pid": std::process::id() }).to_string();
                    if let Err(e) = crate::assets::write_whole(path, pid) {
                        self.error = Some(err!("{}: {e}", path.display()));
                    }
                }
                if let Some(path) = SCREENSHOT.get() {
                    if self.frames >= SCREENSHOT_FRAME && !self.app.busy() {
                        if let Err(e) = save_back_buffer(&s.gl, size.width, size.height, path) {
                            self.error = Some(e);
                        } else {
                            println!("{}: the window on {}", path.display(), s.gl.describe());
                        }
                        event_loop.exit();
                        return;
                    }
                    s.window.request_redraw();
                }
                let _ = s.surface.swap_buffers(&s.context);
                if self.app.redraw_again() {
                    s.window.request_redraw();
                }
                return;
            }
            _ => {}
        }
        if response.repaint || matches!(event, WindowEvent::Resized(_)) {
            s.window.request_redraw();
        }
    }
}

/// The frame just drawn (the back buffer), as a PNG at `path`.
fn save_back_buffer(gl: &Context, w: u32, h: u32, path: &std::path::Path) -> Result<()> {
    let rgba = read_back_buffer(gl, (0, 0, w as i32, h as i32));
    let img =
        image::RgbaImage::from_raw(w, h, rgba).ok_or_else(|| err!("screenshot: buffer size"))?;
    image::imageops::flip_vertical(&img)
        .save(path)
        .map_err(|e| err!("{}: {e}", path.display()))
}

/// The window's state after frame `frame` (see [`report_to`]): the view's
/// pixels as drawn, before the panel covers any of them, hashed.
fn write_report(
    gl: &Context,
    (x, y, w, h): (i32, i32, i32, i32),
    frame: u32,
    app: &mut dyn WindowApp,
    path: &std::path::Path,
) -> Result<()> {
    use std::hash::{Hash, Hasher};
    let rgba = read_back_buffer(gl, (x, y, w, h));
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    rgba.hash(&mut hasher);
    let report = serde_json::json!({
        "frame": frame,
        "pid": std::process::id(),
        "view_hash": format!("{:016x}", hasher.finish()),
        "app": app.report(),
    });
    crate::assets::write_whole(path, report.to_string())
        .map_err(|e| err!("{}: {e}", path.display()))
}

/// The rectangle `(x, y, w, h)` of the default framebuffer's back buffer, RGBA
/// bytes, bottom row first.
fn read_back_buffer(gl: &Context, (x, y, w, h): (i32, i32, i32, i32)) -> Vec<u8> {
    use glow::HasContext;
    let mut rgba = vec![0u8; (w * h * 4) as usize];
    // SAFETY: reads the current context's default framebuffer into a buffer of the rectangle's size.
    unsafe {
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.read_buffer(glow::BACK);
        gl.read_pixels(
            x,
            y,
            w,
            h,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelPackData::Slice(Some(&mut rgba)),
        );
    }
    rgba
}
