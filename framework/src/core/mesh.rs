//! Meshes on the GPU: one VAO, attributes at fixed locations
//! (0 position, 1 normal, 2 uv, 3 tangent vec4 with `w` = handedness).

use crate::geometry::MeshData;
use crate::{err, Context, Result};
use glow::HasContext;

pub const ATTR_POSITION: u32 = 0;
pub const ATTR_NORMAL: u32 = 1;
pub const ATTR_UV: u32 = 2;
pub const ATTR_TANGENT: u32 = 3;

pub struct GpuMesh {
    vao: glow::VertexArray,
    buffers: Vec<glow::Buffer>,
    pub index_count: i32,
    gl: Context,
}

impl GpuMesh {
    /// Uploads `mesh`; the tangent attribute only where the mesh has tangents
    /// (a material without a normal map needs none).
    pub fn new(gl: &Context, mesh: &MeshData) -> Result<Self> {
        mesh.validate("mesh")?;
        // SAFETY: all objects are created and bound on the current context `gl`.
        unsafe {
            let vao = gl
                .create_vertex_array()
                .map_err(|e| err!("glGenVertexArrays: {e}"))?;
            gl.bind_vertex_array(Some(vao));
            let mut buffers = Vec::new();
            let mut attr = |loc: u32, size: i32, data: &[f32]| -> Result<()> {
                let b = gl.create_buffer().map_err(|e| err!("glGenBuffers: {e}"))?;
                gl.bind_buffer(glow::ARRAY_BUFFER, Some(b));
                gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, as_bytes(data), glow::STATIC_DRAW);
                gl.enable_vertex_attrib_array(loc);
                gl.vertex_attrib_pointer_f32(loc, size, glow::FLOAT, false, 0, 0);
                buffers.push(b);
                Ok(())
            };
            let flat3: Vec<f32> = mesh.positions.iter().flat_map(|v| v.to_array()).collect();
            attr(ATTR_POSITION, 3, &flat3)?;
            let flat3: Vec<f32> = mesh.normals.iter().flat_map(|v| v.to_array()).collect();
            attr(ATTR_NORMAL, 3, &flat3)?;
            let flat2: Vec<f32> = mesh.uvs.iter().flat_map(|v| v.to_array()).collect();
            attr(ATTR_UV, 2, &flat2)?;
            if let Some(t) = &mesh.tangents {
                let flat4: Vec<f32> = t.iter().flat_map(|v| v.to_array()).collect();
                attr(ATTR_TANGENT, 4, &flat4)?;
            }
            let ib = gl.create_buffer().map_err(|e| err!("glGenBuffers: {e}"))?;
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ib));
            let idx: Vec<u32> = mesh.indices.iter().flatten().copied().collect();
            gl.buffer_data_u8_slice(
                glow::ELEMENT_ARRAY_BUFFER,
                as_bytes(&idx),
                glow::STATIC_DRAW,
            );
            buffers.push(ib);
            gl.bind_vertex_array(None);
            Ok(Self {
                vao,
                buffers,
                index_count: idx.len() as i32,
                gl: gl.clone(),
            })
        }
    }

    /// `glDrawElements(GL_TRIANGLES, ...)` with this mesh's VAO.
    pub fn draw(&self) {
        self.draw_indices(glow::TRIANGLES, 0..self.index_count);
    }

    /// `glDrawElements(mode, ...)` of the indices in `range` (e.g. `GL_PATCHES`,
    /// three indices a patch, for tessellation).
    pub fn draw_indices(&self, mode: u32, range: std::ops::Range<i32>) {
        // SAFETY: the VAO and its buffers belong to this context; the offset is
        // within the index buffer when `range` is within `0..index_count`.
        unsafe {
            self.gl.bind_vertex_array(Some(self.vao));
            self.gl.draw_elements(
                mode,
                range.len() as i32,
                glow::UNSIGNED_INT,
                range.start * 4,
            );
            self.gl.bind_vertex_array(None);
        }
    }
}

impl Drop for GpuMesh {
    fn drop(&mut self) {
        // SAFETY: the objects belong to this context.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            for &b in &self.buffers {
                self.gl.delete_buffer(b);
            }
        }
    }
}

/// The bytes of a slice of plain numbers, for `glBufferData`.
pub fn as_bytes<T: Copy>(data: &[T]) -> &[u8] {
    // SAFETY: T is a plain number type (f32, u32, u8) with no padding.
    unsafe { std::slice::from_raw_parts(data.as_ptr().cast(), std::mem::size_of_val(data)) }
}
