//! The dynamic cube map, updated frame by frame: the faces that did not change
//! skipped, or one face a frame (time-sliced); and the tests of what a face sees.

use super::run::faces_image;
use super::scene::Marker;
use super::stage::{Call, Passes, Stage, FACE_PLANES};
use super::{CubeTarget, Tasks};
use crate::camera::OrbitCamera;
use crate::core::owned;
use crate::grading::{catch, Failure};
use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Mat4, Vec3};
use glow::HasContext;

/// The dynamic cube map of a side's tasks, updated frame by frame.
pub struct Dynamic<'a> {
    tasks: &'a dyn Tasks,
    pub target: CubeTarget,
    /// The target's objects, the student's task's, deleted with it.
    _owned: (owned::Framebuffer, owned::Texture, owned::Renderbuffer),
    pub stage: Stage,
    last: Option<Vec<Marker>>,
    pub skip: bool,
    /// Time-sliced: after the first full update, at most one face a frame, the
    /// faces that changed waiting their turn (the one after the last rendered
    /// first): a sixth of the cost, a lag of up to six frames.
    pub slice: bool,
    /// Faces that changed and were not rendered yet (time-sliced).
    pending: [bool; 6],
    /// The face the time slice looks at first.
    next: usize,
    gl: Context,
}

/// What one update did.
pub struct Update {
    pub faces: [bool; 6],
    pub calls: Vec<Call>,
    pub mirror_calls: usize,
}

impl<'a> Dynamic<'a> {
    /// Task 1b's target of `size`, checked complete (task 1a names what is not).
    pub fn new(
        gl: &Context,
        tasks: &'a dyn Tasks,
        env: &dyn em::Tasks,
        size: u32,
    ) -> Result<Self, Failure> {
        let stage = Stage::new(gl, env)?;
        let target = catch(|| tasks.create_cube_target(gl, size))?;
        let owned = target.owned(gl);
        // SAFETY: the student's framebuffer, bound for the check, then 0 again.
        let status = unsafe {
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
            let s = gl.check_framebuffer_status(glow::DRAW_FRAMEBUFFER);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            s
        };
        if status != glow::FRAMEBUFFER_COMPLETE {
            let named = catch(|| tasks.framebuffer_error(status))?
                .unwrap_or_else(|| format!("status 0x{status:04X}"));
            return Err(Failure::Error(format!(
                "the cube map's framebuffer is not complete: {named}"
            )));
        }
        Ok(Self {
            tasks,
            target,
            _owned: owned,
            stage,
            last: None,
            skip: true,
            slice: false,
            pending: [false; 6],
            next: 0,
            gl: gl.clone(),
        })
    }

    /// The faces that may have changed since the last update: all at first or
    /// without the skip; else those that see a marker that moved, before or after.
    pub fn faces_to_update(&self, markers: &[Marker]) -> Result<[bool; 6], Failure> {
        let Some(last) = self.last.as_ref().filter(|_| self.skip) else {
            return Ok([true; 6]);
        };
        let mut faces = [false; 6];
        let centre = self.stage.mirror_centre();
        for (before, after) in last.iter().zip(markers) {
            if before == after {
                continue;
            }
            for (f, face) in faces.iter_mut().enumerate() {
                *face |= catch(|| {
                    self.tasks
                        .face_sees(f, centre, before.centre, before.radius)
                        || self.tasks.face_sees(f, centre, after.centre, after.radius)
                })?;
            }
        }
        Ok(faces)
    }

    /// [`Self::update`], unless the mirror (the sphere the cube map is of) is
    /// wholly outside the main camera's frustum, or wholly hidden behind a
    /// marker: then nothing is rendered, and what moved meanwhile is rendered
    /// when it is back in view.
    pub fn update_seen(
        &mut self,
        markers: &[Marker],
        main_viewport: [i32; 4],
        camera: &OrbitCamera,
        aspect: f32,
    ) -> Result<Update, Failure> {
        let view_projection = camera.projection(aspect) * camera.view();
        let (centre, radius) = (self.stage.mirror_centre(), self.stage.mirror_radius());
        let unseen = !sphere_in_view(view_projection, centre, radius)
            || markers
                .iter()
                .any(|m| sphere_hides(camera.eye(), m, centre, radius));
        if self.skip && self.last.is_some() && unseen {
            return Ok(Update {
                faces: [false; 6],
                calls: vec![],
                mirror_calls: 0,
            });
        }
        self.update(markers, main_viewport)
    }

    /// Renders the faces that may have changed (task 3, with task 2's cameras),
    /// or one of them when time-sliced.
    pub fn update(
        &mut self,
        markers: &[Marker],
        main_viewport: [i32; 4],
    ) -> Result<Update, Failure> {
        let changed = self.faces_to_update(markers)?;
        let faces = if self.slice && self.last.is_some() {
            for (p, c) in self.pending.iter_mut().zip(changed) {
                *p |= c;
            }
            let mut one = [false; 6];
            if let Some(f) = (0..6)
                .map(|k| (self.next + k) % 6)
                .find(|f| self.pending[*f])
            {
                one[f] = true;
                self.pending[f] = false;
                self.next = (f + 1) % 6;
            }
            one
        } else {
            // What a time slice left waiting, too: switched off, it is not lost.
            let all = std::array::from_fn(|f| changed[f] || self.pending[f]);
            self.pending = [false; 6];
            all
        };
        let mut passes = Passes {
            stage: &self.stage,
            markers,
            target: self.target,
            calls: vec![],
            mirror_calls: 0,
        };
        if faces.iter().any(|f| *f) {
            let (tasks, centre) = (self.tasks, self.stage.mirror_centre());
            let views: [Mat4; 6] = catch(|| std::array::from_fn(|f| tasks.face_view(centre, f)))?;
            let projection = catch(|| tasks.face_projection(FACE_PLANES.0, FACE_PLANES.1))?;
            let target = self.target;
            catch(|| {
                tasks.render_faces(
                    &self.gl,
                    &target,
                    faces,
                    &super::Cameras { views, projection },
                    main_viewport,
                    &mut passes,
                )
            })?;
        }
        let (calls, mirror_calls) = (passes.calls, passes.mirror_calls);
        self.last = Some(markers.to_vec());
        Ok(Update {
            faces,
            calls,
            mirror_calls,
        })
    }

    /// The scene from the main camera: the surroundings, then the mirror.
    pub fn draw(&self, markers: &[Marker], camera: &OrbitCamera, aspect: f32) {
        let (view, projection) = (camera.view(), camera.projection(aspect));
        self.stage.draw_surroundings(markers, view, projection);
        self.stage.draw_mirror(self.target.cube, view, projection);
    }

    /// The cube's six faces side by side (+X … -Z), sRGB, top row first.
    pub fn faces_image(&self) -> image::RgbaImage {
        faces_image(&self.gl, self.target.cube, self.target.size)
    }
}

/// The face side at which a mirror sphere of `radius` at `centre`, seen by
/// `camera` in a picture `height` pixels high, shows about one texel a pixel:
/// its disc is `D ≈ height · radius / (distance · tan(fov/2))` pixels across;
/// at its centre the reflected direction turns `4/D` radians a pixel (twice the
/// normal's `2/D`), and a face's centre texel spans `π/(2N)`: `N = πD/8`,
/// rounded up to a power of two, 16 to 1024.
pub fn face_size_for(camera: &OrbitCamera, height: u32, centre: Vec3, radius: f32) -> u32 {
    let distance = (camera.eye() - centre).length().max(radius * 1.001);
    let disc = height as f32 * radius / (distance * (camera.fov_y / 2.0).tan());
    let n = std::f32::consts::PI * disc / 8.0;
    (n.max(1.0).ceil() as u32)
        .next_power_of_two()
        .clamp(16, 1024)
}

/// Whether the opaque sphere `front` hides the whole sphere `(centre, radius)`
/// from `eye`: the hidden sphere's cone of sight lies within `front`'s (every
/// ray towards it meets `front`), and `front` lies wholly nearer.
pub fn sphere_hides(eye: Vec3, front: &Marker, centre: Vec3, radius: f32) -> bool {
    let (to_front, to_back) = (front.centre - eye, centre - eye);
    let (df, db) = (to_front.length(), to_back.length());
    if df <= front.radius || db <= radius || df + front.radius > db - radius {
        return false;
    }
    let between = to_front.angle_between(to_back);
    between + (radius / db).asin() <= (front.radius / df).asin()
}

/// Whether a sphere may be inside the frustum of `view_projection`: not wholly
/// outside one of its six planes (Gribb & Hartmann's extraction from the matrix).
pub fn sphere_in_view(view_projection: Mat4, centre: Vec3, radius: f32) -> bool {
    let m = view_projection.transpose();
    let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
    [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2]
        .iter()
        .all(|p| {
            let n = p.truncate();
            (n.dot(centre) + p.w) / n.length() >= -radius
        })
}
