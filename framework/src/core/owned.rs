//! GL objects that delete themselves. A pass that creates its objects with the
//! slide's calls (`gl.create_texture()`, the student's `glGenFramebuffers`)
//! hands each name to one of these, which deletes it on the context that made
//! it when dropped: no lab writes a `Drop` of raw deletes, and none can forget
//! one object of several.

use crate::{err, Context, Result};
use glow::HasContext;

macro_rules! owned {
    ($(#[$doc:meta])* $name:ident, $raw:ty, $create:ident, $delete:ident) => {
        $(#[$doc])*
        pub struct $name {
            /// The GL name, for the calls that take it.
            pub raw: $raw,
            gl: Context,
        }

        impl $name {
            /// A new object of this kind on `gl`.
            pub fn new(gl: &Context) -> Result<Self> {
                // SAFETY: a plain creation on a current context.
                let raw = unsafe { gl.$create() }
                    .map_err(|e| err!(concat!(stringify!($create), ": {}"), e))?;
                Ok(Self::adopt(gl, raw))
            }

            /// Takes `raw`, made on `gl` by other code, to delete it when dropped.
            pub fn adopt(gl: &Context, raw: $raw) -> Self {
                Self { raw, gl: gl.clone() }
            }

            /// Gives the name up, undeleted: whoever takes it deletes it.
            pub fn into_raw(self) -> $raw {
                let this = std::mem::ManuallyDrop::new(self);
                // SAFETY: `this` is never used or dropped again; its context
                // handle is dropped once, here.
                drop(unsafe { std::ptr::read(&this.gl) });
                this.raw
            }
        }

        impl Drop for $name {
            fn drop(&mut self) {
                // SAFETY: the object was made on this context and is deleted once.
                unsafe { self.gl.$delete(self.raw) }
            }
        }

        impl std::fmt::Debug for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_tuple(stringify!($name)).field(&self.raw).finish()
            }
        }
    };
}

owned!(
    /// A texture object of any target (2D, cube map).
    Texture, glow::Texture, create_texture, delete_texture
);
owned!(
    /// A vertex array object.
    VertexArray, glow::VertexArray, create_vertex_array, delete_vertex_array
);
owned!(
    /// A buffer object.
    Buffer, glow::Buffer, create_buffer, delete_buffer
);
owned!(
    /// A framebuffer object (the helper that also allocates its attachments is
    /// [`super::Framebuffer`]).
    Framebuffer, glow::Framebuffer, create_framebuffer, delete_framebuffer
);
owned!(
    /// A renderbuffer object.
    Renderbuffer, glow::Renderbuffer, create_renderbuffer, delete_renderbuffer
);
